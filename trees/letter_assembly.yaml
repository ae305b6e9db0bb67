# TLPC (paper 001): the person teaches orderings of lettered parts by demonstration; a deep
# Q-network pre-trained on them (DQfD) predicts the next part, fetches it, and learns from the
# person's accept or reject. hrc run letter_assembly --physics kinematic --period 0.1 --episodes 3
version: 1
name: letter_assembly
description: >
  The person and the robot build words of lettered wooden parts, one word per episode (a
  collaboration). Teaching phase (once per robot: a taught profile skips it): the person lays
  out each of their orderings in their primary workspace, the robot reads the sequence from the
  scene and adds it to its demonstrations, and the person puts the parts back. Learning phase:
  the robot pre-trains on the demonstrations while the person puts down the first part or few
  of the word they build now. Prediction-collaboration: the robot reads the sequence in the
  person's workspace, its DQfD policy picks the next part, the robot picks it from the
  secondary workspace and hands it over; the person accepts it into their workspace (+1) or
  puts it back on its spot (-1), and the robot learns from that before the next fetch. The
  episode succeeds when the person's word is complete.
scene: lettered_blocks
participant: tlpc_01

blackboard:
  teach: true            # false: no teaching phase; the robot learns from accepts and rejects alone
  pretrain_steps: 1000   # the learning phase's pre-training steps
  verdict: 0.0           # the reward of the last fetch

# DQfD of Section IV.B (policies/dqfd.py): the options are the fourteen letters below (the two O
# parts are one action; either is fetched). `kind: state_machine` is the paper's earlier approach.
policies:
  next_part: {kind: dqfd, max_length: 8}

subtrees:
  fetch:
    doc: The robot fetches a part with this letter from the secondary workspace and hands it over.
    ports:
      letter: {type: string, doc: "the letter of the part"}
    root:
      sequence:
        - workspace_state: {letter: "{letter}", part: part}
        - check: {key: part, op: exists}        # a free part has the letter
        - pick: {part: "{part}"}
        - handover: {part: "{part}"}

  clear:
    doc: The person puts every part of their workspace back on its spot.
    root:
      sequence:
        - workspace_state: {parts: row}
        - for_each:
            items: "{row}"
            as: part
            child: {person_return: {part: "{part}"}}

  teaching:
    doc: The teaching and learning phases, once per robot (a policy that was shown orderings skips them).
    ports:
      teach: {type: boolean, default: true, doc: "false: skip teaching (learn from accepts and rejects alone)"}
      steps: {type: integer, default: 1000, doc: "pre-training steps"}
    root:
      selector:
        children:
          - check: {key: teach, op: "==", value: false}
          - sequence:
              name: taught
              children:
                - demonstrations: {policy: next_part, count: shown}
                - check: {key: shown, op: ">", value: 0}
          - sequence:
              name: teach
              children:
                - force_success:
                    child:
                      repeat:
                        times: 10             # orderings at most; the paper's participants show three
                        child:
                          sequence:
                            name: demonstration
                            children:
                              - person_demonstrates: {ordering: word}
                              - for_each:
                                  items: "{word}"
                                  as: letter
                                  child: {person_add: {letter: "{letter}"}}
                              - workspace_state: {sequence: demonstrated}   # observed, not told
                              - demonstrate: {policy: next_part, sequence: "{demonstrated}"}
                              - clear: {}
                - pretrain: {policy: next_part, steps: "{steps}"}

  person_takes:
    doc: The person takes the part handed to them into their workspace, or puts it back.
    ports:
      part: {type: string, doc: "the part in their hand"}
      accepted: {type: boolean, doc: "their verdict"}
    root:
      selector:
        children:
          - sequence:
              name: accepts
              children:
                - check: {key: accepted, op: "==", value: true}
                - person_add: {part: "{part}"}
          - person_return: {part: "{part}"}     # rejected: back on its spot

root:
  sequence:
    - teaching: {teach: "{teach}", steps: "{pretrain_steps}"}
    - person_begins: {head_start: head}     # while the robot learns, the person starts their word
    - for_each:
        items: "{head}"
        as: letter
        child: {person_add: {letter: "{letter}"}}
    - force_success:
        child:
          repeat:
            times: 120            # fetches at most
            child:
              sequence:
                name: fetch_round
                children:
                  - workspace_state: {sequence: seq, free: free}      # the state, from the scene
                  - person_done: {sequence: "{seq}", done: complete}
                  - check: {key: complete, op: "==", value: false}
                  - force_success:
                      child:
                        choose:
                          policy: next_part
                          observe: {sequence: seq, available: free}
                          decision: fetched
                          children:
                            - fetch: {name: R, letter: R}
                            - fetch: {name: O, letter: O}
                            - fetch: {name: B, letter: B}
                            - fetch: {name: T, letter: T}
                            - fetch: {name: M, letter: M}
                            - fetch: {name: A, letter: A}
                            - fetch: {name: C, letter: C}
                            - fetch: {name: E, letter: E}
                            - fetch: {name: H, letter: H}
                            - fetch: {name: I, letter: I}
                            - fetch: {name: L, letter: L}
                            - fetch: {name: N, letter: N}
                            - fetch: {name: S, letter: S}
                            - fetch: {name: U, letter: U}
                  - workspace_state: {in_hand: in_hand}
                  - person_verdict:       # +1 accepted; -1 rejected, or nothing reached their hand
                      sequence: "{seq}"
                      letter: "{fetched}"
                      handed: "{in_hand}"
                      accepted: accepted
                      reward: verdict
                  - force_success:
                      child:
                        sequence:
                          children:
                            - check: {key: in_hand, op: exists}
                            - person_takes: {part: "{in_hand}", accepted: "{accepted}"}
                  - workspace_state: {sequence: after}
                  - person_done: {sequence: "{after}", done: complete}
                  - selector:
                      children:
                        - sequence:
                            children:
                              - check: {key: complete, op: "==", value: true}
                              - reward: {value: "{verdict}", final: true}   # the word is complete
                        - reward: {value: "{verdict}", observe: {sequence: after}}
    - workspace_state: {sequence: built}
    - person_done: {sequence: "{built}", done: complete}
    - check: {key: complete, op: "==", value: true}     # the person's word is complete
