version: 1
root:
  sequence:
    - wait:
      seconds: 1
