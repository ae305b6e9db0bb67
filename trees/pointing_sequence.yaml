# Transparent TD learning (paper 003): the robot learns by Q-learning to point at five coloured
# balls in the sequence its teacher has in mind, from the teacher's joystick; in the transparent
# condition the TD error drives its movement, gaze and face. One episode is one epoch (five
# actions); a session is up to 20 epochs:
#   hrc run pointing_sequence --physics kinematic --episodes 20 --set condition=mechanical
version: 1
name: pointing_sequence
description: >
  Each epoch the robot points at one ball after the other, five times. A td_expressive policy
  chooses the ball for the step the robot is at; the teacher moves the joystick while the robot
  acts, and the reward is the joystick over the action (Eq. 10) or over the window from the
  anticipatory signal (reward_window: anticipatory). Mechanical condition: the robot only points,
  never looks at the ball, and keeps a neutral face. Transparent condition: with the step's last
  TD error >= 0 the robot looks at the ball first (an anticipatory gaze) and points at once
  (certain); with TD < 0, or none yet, it moves its hand in mid-air with a face of doubt, then
  looks at the ball and points (uncertain); after each action its face shows the TD error
  (Table I) for a few seconds.
scene: coloured_balls
participant: td_01

blackboard:
  condition: transparent    # mechanical or transparent (--set condition=mechanical)
  reward_window: action     # action: Eq. 10's mean over the action; anticipatory: Sec. VI-B's window
  reward_sign: false        # with reward_window anticipatory: the reward is the sign of the peak
  face_hold_s: 3.0          # how long the face shows the TD error before going back to neutral
  gaze_hold_s: 3.0          # how long the robot looks at the ball before pointing (Fig. 5(b): 0-3 s)
  # the pointing: the gesture towards the ball, then its maintenance phase (the arm held still);
  # "The duration of both was the same" (Sec. IV-B): 2.5 s each, as long as the iCub's slowest
  # gesture from rest at the skill's speed (2.3-2.5 s to the five balls; shorter ones are stretched)
  point_gesture_s: 2.5
  point_hold_s: 2.5
  hesitation_s: 6.0         # the thoughtful mid-air movement of an uncertain action (Fig. 5(c): 0-6 s)
  # where the iCub's short arm can point from and hover (m, degrees): measured within its reach
  point_distance: 0.15      # the hand this far from the ball ...
  point_elevation_deg: 20   # ... and this high above it, seen from the ball
  hover_height: 0.12        # an uncertain action's hand over the table ...
  hover_standoff: 0.05      # ... short of the ball ...
  hover_droop: 0.5          # ... looking forward and down

# Q-learning 5 x 5 of Sec. III-E (policies/td_expressive.py): the states are the steps 0..4 (5 is
# the final state), the options the five balls of the choose below.
policies:
  pointer: {kind: td_expressive}

root:
  sequence:
    - check: {key: condition, op: in, value: [mechanical, transparent]}   # a typo fails here, not later
    - for_each:
        items: [1, 2, 3, 4, 5]    # the step after each action; 5 is the epoch's final state
        as: next
        index: step               # the state: the step of the sequence the robot is at
        child:
          sequence:
            name: action
            children:
              - joystick:             # the teacher's joystick, read at 100 Hz while the robot acts
                  sees: {step: "{step}", gaze: "{seen_gaze}", pointing: "{seen_pointing}", hand: "{seen_hand}"}
                  samples: feedback
                  child:
                    robot_cues:       # what the teacher can see of the robot, measured each tick
                      targets: [ball_red, ball_green, ball_blue, ball_yellow, ball_purple]
                      gaze: seen_gaze
                      pointing: seen_pointing
                      hand: seen_hand
                      child:
                        sequence:
                          children:
                            - choose:
                                policy: pointer
                                observe: {step: "{step}"}
                                decision: chosen
                                children:
                                  - set: {name: red, key: ball, value: ball_red}
                                  - set: {name: green, key: ball, value: ball_green}
                                  - set: {name: blue, key: ball, value: ball_blue}
                                  - set: {name: yellow, key: ball, value: ball_yellow}
                                  - set: {name: purple, key: ball, value: ball_purple}
                            - expression: {policy: pointer, movement: movement}
                            - selector:
                                children:
                                  - sequence:
                                      name: mechanical          # it only points: no gaze, a neutral face
                                      children:
                                        - check: {key: condition, op: "==", value: mechanical}
                                        - stamp: {key: signal_at}
                                        - point: {target: "{ball}", gesture_s: "{point_gesture_s}", hold_s: "{point_hold_s}", distance: "{point_distance}", elevation_deg: "{point_elevation_deg}"}
                                  - sequence:
                                      name: certain             # TD >= 0: anticipatory gaze, then the pointing
                                      children:
                                        - check: {key: movement, op: "==", value: certain}
                                        - stamp: {key: signal_at}
                                        - gaze: {target: "{ball}", hold_s: "{gaze_hold_s}"}
                                        - point: {target: "{ball}", gesture_s: "{point_gesture_s}", hold_s: "{point_hold_s}", distance: "{point_distance}", elevation_deg: "{point_elevation_deg}"}
                                  - sequence:
                                      name: uncertain           # TD < 0: Fig. 3's thoughtful movement, final gaze, pointing
                                      children:
                                        - face: {expression: doubt}
                                        - hesitate: {target: "{ball}", duration_s: "{hesitation_s}", height: "{hover_height}", standoff: "{hover_standoff}", droop: "{hover_droop}"}
                                        - face: {expression: neutral}
                                        - stamp: {key: signal_at}
                                        - gaze: {target: "{ball}", hold_s: "{gaze_hold_s}"}
                                        - point: {target: "{ball}", gesture_s: "{point_gesture_s}", hold_s: "{point_hold_s}", distance: "{point_distance}", elevation_deg: "{point_elevation_deg}"}
              - joystick_reward:
                  samples: "{feedback}"
                  window: "{reward_window}"
                  signal_at: "{signal_at}"
                  sign: "{reward_sign}"
                  reward: r
              - reward: {value: "{r}", observe: {step: "{next}"}}
              - selector:
                  children:
                    - check: {key: condition, op: "==", value: mechanical}
                    - sequence:
                        name: show_td                 # Table I, right after the TD error is computed
                        children:
                          - expression: {policy: pointer, face: face}
                          - face: {expression: "{face}", hold_s: "{face_hold_s}"}
              - gaze: {target: head_rest}             # back to rest: the head ahead, the arm home
              - go_home: {}
