# MRLC (paper 004): robot and person build a Jenga tower together; a Double DQN reads the person's
# intention from what they say and their body and hand gestures, and learns from their spoken
# feedback. hrc run jenga_tower --participant mrlc_01 --physics kinematic --episodes 2
version: 1
name: jenga_tower
description: >
  Robot and person build a twelve-block Jenga tower together, one round at a time. Each round
  the person means one of Table 2's six intentions and expresses it by their habits: a sentence
  (its keyword class, Table 1), a body gesture and a hand gesture, each read by a classifier
  that errs. A choose node with the Double-DQN policy picks the intention from the three
  classes; its branch turns the intention into the robot's motions (Motion_robot = Motion -
  Motion_user, the assignment below) and runs them: stop, hand a block over, pick one, take
  one from the person's hand, put the held one aside, put it on the tower. The person says
  what they think of it (or nothing) and the sentence's sentiment is the reward (Eq. 2); a
  block left in their hand they put on the tower themselves. The episode ends when the tower
  is complete.
scene: jenga
participant: mrlc_01

blackboard:
  # Table 1: the speech keywords and their category numbers (the longest phrase in a sentence wins)
  keywords:
    "stop": 1
    "take a block": 2
    "put the block on": 3
    "hand me the block": 4
    "take the block": 5
    "put the block aside": 6
    "there is your block": 7
  reward: 0.0               # Eq. 2's reward of the last round (delivered once s' is perceived)
  complete: false           # the tower has all its blocks
  blocks: 12                # the blocks the tower is built of (four layers of three)

# The Double DQN of Eqs. 1-4 and Algorithm 1 (policies/ddqn.py); its options are the six
# branches below, in Table 2's order. `hrc experiment mrlc` compares it with naive Bayes (Eq. 6).
policies:
  intent: {kind: ddqn}

# Sec. 3.6: M(intention, subtask) and M(subtask, motion). A motion whose name starts with "user "
# is the person's: they do it before the robot acts (the paper's example, where the person has
# already picked up a block), so it is in Motion_user and the robot does the rest.
assignment:
  intentions:
    stop: [stop_immediately]
    give_block: [give_the_user_a_block]
    pick_block: [pick_up_a_block]
    take_from_user: [get_block_from_user]
    put_aside: [put_the_block_aside]
    put_on_tower: [put_the_block_on_the_tower]
  subtasks:
    stop_immediately: [robot stops]
    give_the_user_a_block: [robot picks up a block, robot hands the block to the user]
    pick_up_a_block: [robot picks up a block]
    get_block_from_user: [user picks up a block, robot takes the block from the user's hand]
    put_the_block_aside: [robot puts the block aside]
    put_the_block_on_the_tower: [robot puts the block on the tower]

subtrees:
  robot_motion:
    doc: One motion of the robot's share, as real skills (fails if it cannot be done now).
    ports:
      motion: {type: string, doc: "a motion of M(subtask, motion)"}
    root:
      sequence:
        - tower_state: {gripper_holds: held, next_block: block}
        - selector:
            name: motion
            children:
              - sequence:
                  name: stops
                  children:
                    - check: {key: motion, op: "==", value: robot stops}
                    - stop: {hold_s: 0.5}
              - sequence:
                  name: picks
                  children:
                    - check: {key: motion, op: "==", value: robot picks up a block}
                    - selector:
                        children:
                          - check: {key: held, op: exists}     # already in the gripper
                          - sequence:
                              children:
                                - check: {key: block, op: exists}
                                - pick: {part: "{block}"}
              - sequence:
                  name: hands_over
                  children:
                    - check: {key: motion, op: "==", value: robot hands the block to the user}
                    - check: {key: held, op: exists}
                    - selector:
                        children:
                          - handover: {part: "{held}"}
                          - sequence:       # not taken: out of the person's way, and it failed
                              children:
                                - go_home: {speed: 0.25}   # slowly, the block still in the fingers
                                - always_failure: {reason: failed}
              - sequence:
                  name: takes
                  children:
                    - check: {key: motion, op: "==", value: "robot takes the block from the user's hand"}
                    - receive: {max_wait_s: 2.0}
              - sequence:
                  name: puts_aside
                  children:
                    - check: {key: motion, op: "==", value: robot puts the block aside}
                    - check: {key: held, op: exists}
                    - place: {part: "{held}", place: place_aside}
                    - go_home: {}           # out of the person's way
              - sequence:
                  name: stacks
                  children:
                    - check: {key: motion, op: "==", value: robot puts the block on the tower}
                    - check: {key: held, op: exists}
                    - stack: {part: "{held}"}
                    - go_home: {}           # away from the tower, where the person stacks too
              - always_failure: {reason: unreachable}   # a motion the robot cannot do

  intention:
    doc: Carry out an intention - the robot's share of its motions (Sec. 3.6).
    ports:
      intention: {type: string, doc: "the intention (Table 2)"}
    root:
      sequence:
        - tower_state: {person_holds: in_hand}
        - selector:                # Motion_user: what the person has done, read from the scene
            children:
              - sequence:
                  children:
                    - check: {key: in_hand, op: exists}
                    - set: {key: user_done, value: [user picks up a block]}
              - set: {key: user_done, value: []}
        - assign: {intention: "{intention}", user_done: "{user_done}", motions: motions}
        - for_each:
            items: "{motions}"
            as: motion
            child: {robot_motion: {motion: "{motion}"}}

  person_motion:
    doc: A motion the person does themselves (their share of Motion).
    ports:
      motion: {type: string}
    root:
      selector:
        children:
          - sequence:
              children:
                - check: {key: motion, op: "==", value: user picks up a block}
                - tower_state: {next_block: block}
                - check: {key: block, op: exists}
                - person_fetch: {part: "{block}"}
          - always_failure: {reason: unreachable}

root:
  sequence:
    - force_success:
        child:
          repeat:
            times: 150             # rounds at most; from scratch the policy took 15-95 (seeds 0-9)
            child:
              sequence:
                name: round
                children:
                  - tower_state: {next_slot: slot, person_holds: in_hand, gripper_holds: held}
                  - check: {key: slot, op: "<", value: "{blocks}"}       # the tower is not complete
                  # s: what the robot perceives of the person's next intention (Algorithm 1)
                  - perceive:
                      situation: {robot_holding: held, person_holding: in_hand}
                      keywords: "{keywords}"
                      speech: speech
                      body: body
                      hand: hand
                      user_motions: user_motions
                  # the last round's reward, now that its s' is known (skipped in the first round)
                  - reward: {value: "{reward}", observe: {speech: speech, body: body, hand: hand}}
                  - force_success:          # the person's own motions first (e.g. taking a block)
                      child:
                        for_each:
                          items: "{user_motions}"
                          as: motion
                          child: {person_motion: {motion: "{motion}"}}
                  - force_success:
                      child:
                        choose:
                          policy: intent
                          observe: {speech: speech, body: body, hand: hand}
                          decision: done
                          children:
                            - intention: {name: stop, intention: stop}
                            - intention: {name: give_block, intention: give_block}
                            - intention: {name: pick_block, intention: pick_block}
                            - intention: {name: take_from_user, intention: take_from_user}
                            - intention: {name: put_aside, intention: put_aside}
                            - intention: {name: put_on_tower, intention: put_on_tower}
                  - spoken_feedback: {done: "{done}", reward: reward}        # Eq. 2
                  - force_success:          # a block in the person's hand: they put it on the tower
                      child:
                        sequence:
                          children:
                            - tower_state: {person_holds: in_hand}
                            - check: {key: in_hand, op: exists}
                            - person_stack: {part: "{in_hand}"}
    - reward: {value: "{reward}", final: true}      # the last decision ends the collaboration
    - tower_state: {next_slot: slot}
    - check: {key: slot, op: ">=", value: "{blocks}"}                   # the tower is complete
