# Hand parts over until the person has all of them, refusals included (issue 28).
# hrc run hand_over_until_done --physics kinematic   (picky asks for roof_left, base, front_panel: two refusals)
version: 1
name: hand_over_until_done
description: >
  The robot hands three birdhouse parts over in its own order — the front of `parts_left` — while
  the person says which part they need now and refuses any other. A refused part goes back on the
  table and stays in `parts_left`, to be offered again in a later round; only a part the person
  took leaves it. The loop runs until `parts_left` is empty, so the episode succeeds only once the
  person has every part, and fails (after 9 rounds) if they never take one. A for_each would offer
  each part once, so a refused part would never be offered again.
scene: birdhouse
participant: picky            # a scripted person: orchestrator/hri/profiles/picky.yaml

blackboard:
  parts_left: [base, front_panel, roof_left]   # the robot's order; each part leaves once taken
  refused: []                                    # every part the person refused, in order

root:
  sequence:
    name: hand_over_until_done
    children:
      - repeat_until:
          name: until_all_taken
          attempts: 9                  # n (n + 1) / 2 rounds hand n parts over in any order
          children:
            - sequence:                # the condition: nothing left to hand over
                name: all_taken
                children:
                  - length: {key: parts_left, count: left}
                  - check: {key: left, op: "==", value: 0}
            - sequence:                # the body: one offer
                name: offer_next
                children:
                  - request_part: {parts: "{parts_left}", part: wanted}
                  - pop: {key: parts_left, value: part}            # the front of the robot's queue ...
                  - append: {key: parts_left, value: "{part}"}     # ... to its back: it leaves once taken
                  - pick: {part: "{part}", speed: 0.6}
                  - selector:
                      name: give
                      children:
                        - sequence:
                            name: taken
                            children:
                              - handover:
                                  part: "{part}"
                                  requested: "{wanted}"
                                  speed: 0.5
                                  drop_off_distance: middle
                              - remove: {key: parts_left, value: "{part}"}
                        - sequence:
                            name: refused             # back where it was; still in parts_left
                            children:
                              - place: {part: "{part}", place: start, speed: 0.6}
                              - append: {key: refused, value: "{part}"}
      - go_home: {speed: 0.6}
