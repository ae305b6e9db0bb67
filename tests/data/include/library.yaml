version: 1
name: library
subtrees:
  fetch:
    ports:
      part: {type: string}
      done: {direction: out}
    root:
      sequence:
        - wait: {seconds: 0.1}
        - set: {key: done, value: "{part}"}
