version: 1
subtrees:
  a:
    root:
      sequence: [b]
  b:
    root:
      selector: [always_failure, a]
root: a
