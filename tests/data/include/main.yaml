version: 1
name: uses_library
include: [library.yaml]
root:
  sequence:
    - fetch: {part: base}
    - fetch: {part: tray, done: last}
    - check: {key: last, value: tray}
