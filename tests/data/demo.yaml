version: 1
name: demo
blackboard: {parts: [a, b]}
subtrees:
  fetch:
    ports:
      part: {doc: the part, type: string}
      done: {direction: out}
    root:
      sequence:
        - wait: {seconds: 0.2}
        - set: {key: done, value: true}
root:
  sequence:
    name: main
    children:
      - for_each:
          items: "{parts}"
          as: part
          child:
            fetch: {part: "{part}", done: fetched}
      - parallel:
          success: one
          children: [always_success, running]
