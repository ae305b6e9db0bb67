# The spine of every task tree, without physics: run it with `hrc run assembly_demo`.
version: 1
name: assembly_demo
description: >
  The robot fetches three parts in turn and hands each over once the person is ready. The
  person is stood in for by a parallel branch that becomes ready after half a second; waits stand
  in for the motions that the skill library adds. Shows blackboard values, a subtree with ports,
  for_each, parallel, retry, timeout, a selector as a fallback and checks.

blackboard:
  parts: [base, tray, ring]
  person_ready: null        # written by the person branch
  last_part: null           # written by each fetch_part instance

subtrees:
  fetch_part:
    doc: Fetch one part and hand it over; give up on it after 3 simulated seconds.
    ports:
      part: {type: string, doc: the part to fetch}
      ready: {doc: the key that says the person is ready to take a part}
      handed_over: {direction: out, doc: the key that receives the part once handed over}
    root:
      timeout:
        seconds: 3.0
        child:
          sequence:
            - wait: {seconds: 0.4, name: pick}          # stands in for the pick motion
            - retry:
                attempts: 2
                child:
                  sequence:
                    name: handover
                    children:
                      - wait_for: {key: ready, op: "==", value: true}
                      - wait: {seconds: 0.3}            # stands in for the handover motion
            - set: {key: handed_over, value: "{part}"}

root:
  parallel:
    name: assembly
    success: all
    children:
      - sequence:
          name: person
          children:
            - wait: {seconds: 0.5}
            - set: {key: person_ready, value: true}
      - sequence:
          name: robot
          children:
            - for_each:
                items: "{parts}"
                as: part
                child:
                  fetch_part: {part: "{part}", ready: "{person_ready}", handed_over: last_part}
            - selector:
                name: confirm
                children:
                  - check: {key: last_part, value: ring}
                  - always_failure: {reason: wrong_last_part}
