# ERAO (paper 000): the robot hands birdhouse parts to a person and adapts how it moves to their
# emotions. hrc run birdhouse_handover --participant impatient --physics kinematic --episodes 3
version: 1
name: birdhouse_handover
description: >
  The person asks for the birdhouse parts one at a time. For each request, nested choose nodes
  — ERAO's two layers of Q-tables over the person's emotion — pick the adjustment type and then
  its sub-action, which sets the handover's speed (or a stop: halting near the person until they
  are ready), drop-off distance or delay before moving, or makes the robot fetch the wrong part; the person refuses a wrong part, so the robot puts it
  back where it was and fetches the right one. The person's next emotion, from what the handover measurably
  did and as the emotion recogniser reports it, is the reward of both layers (the paper's Eq. 1).
scene: birdhouse
participant: cautious

blackboard:
  parts: [base, front_panel, back_panel, left_panel, right_panel, roof_left, roof_right, perch]
  done: []
  emotion: neutral          # the person's emotion, the state of both layers
  speed: 0.6                # the handover's speed scale (movement_speed; 0.6 is 'default')
  halt: 0.0                 # m: 'stop' halts this far short of the offer until the person is ready
  drop_off: middle          # drop_off_distance
  delay: 0.0                # reaction_time, s
  fetch: null               # the part the robot fetches (success_rate: the right one or another)

# One birdhouse is one episode. The robot keeps its handover settings, and the person their
# mood, from one birdhouse to the next of a run: an adjustment lasts until ERAO changes it.
carry: [emotion, speed, halt, drop_off, delay]

# ERAO's two layers (policies/erao.py). Each low layer's `prior` is the designer's expectation of
# which sub-action relieves which negative emotion — what pre-training (hrc experiment erao)
# rewards (Eq. 1: the preferred option +R, another -R, an emotion with no preference 0). It is
# general handover lore, not any person's profile: fear of a robot moving near them -> stop
# until they are ready; anger -> do not keep them waiting; surprise -> make sure it is the part
# they asked for; disgust (aversion) -> keep the robot out of their space, far. Happiness,
# neutral and sadness have no preferred adjustment. The person, not the prior, has the last word:
# personalisation learns from their emotions.
# alpha and gamma (Eq. 2; alpha is Eq. 5's too): the paper gives none for its own learner; the
# only values it names are those with which a robot's Q-learning in its related work "achieved
# optimal performance with a learning rate of 0.4 and a discount factor of 0.6" (papers/000,
# Sec. II-B, Svaco et al.). Declared once for every layer and every person (issue 23); the
# textbook 0.1 / 0.9 of before is the ablation docs/ablations/erao-textbook-alpha-gamma.diff.
policies:
  adjustment: {kind: erao, layer: high, alpha: 0.4, gamma: 0.6}
  movement_speed: {kind: erao, prior: {fear: stop}, alpha: 0.4, gamma: 0.6}
  drop_off_distance: {kind: erao, prior: {disgust: far}, alpha: 0.4, gamma: 0.6}
  reaction_time: {kind: erao, prior: {anger: no_delay}, alpha: 0.4, gamma: 0.6}
  success_rate: {kind: erao, prior: {surprise: correct}, alpha: 0.4, gamma: 0.6}

subtrees:
  give:
    doc: Pick a part and hand it over as the adjustment says.
    ports:
      part: {type: string}
      requested: {type: string}
      speed: {type: number}
      halt: {type: number}
      drop_off: {type: string}
      delay: {type: number}
      experience: {direction: out}
    root:
      sequence:
        - pick: {part: "{part}", speed: 0.6}
        - handover:
            part: "{part}"
            requested: "{requested}"
            speed: "{speed}"
            halt_m: "{halt}"
            drop_off_distance: "{drop_off}"
            delay_s: "{delay}"
            experience: experience

root:
  repeat:
    times: 8
    child:
      sequence:
        name: one_part
        children:
          - request_part: {parts: "{parts}", done: "{done}", part: wanted, other: other}
          - set: {key: fetch, value: "{wanted}"}
          - choose:
              policy: adjustment
              observe: {emotion: "{emotion}"}
              children:
                - choose:
                    name: movement_speed
                    policy: movement_speed
                    observe: {emotion: "{emotion}"}
                    children:
                      - sequence:     # halt 0.15 m short of the offer until they are ready, then slowly
                          name: stop
                          children:
                            - set: {key: speed, value: 0.3}
                            - set: {key: halt, value: 0.15}
                      - sequence:
                          name: slow
                          children:
                            - set: {key: speed, value: 0.3}
                            - set: {key: halt, value: 0.0}
                      - sequence:
                          name: default
                          children:
                            - set: {key: speed, value: 0.6}
                            - set: {key: halt, value: 0.0}
                - choose:
                    name: drop_off_distance
                    policy: drop_off_distance
                    observe: {emotion: "{emotion}"}
                    children:
                      - set: {name: close, key: drop_off, value: close}
                      - set: {name: middle, key: drop_off, value: middle}
                      - set: {name: far, key: drop_off, value: far}
                - choose:
                    name: reaction_time
                    policy: reaction_time
                    observe: {emotion: "{emotion}"}
                    children:
                      - set: {name: no_delay, key: delay, value: 0.0}
                      - set: {name: slight_delay, key: delay, value: 1.0}
                      - set: {name: heavy_delay, key: delay, value: 3.0}
                - choose:
                    name: success_rate
                    policy: success_rate
                    observe: {emotion: "{emotion}"}
                    children:
                      - set: {name: correct, key: fetch, value: "{wanted}"}
                      - set: {name: incorrect, key: fetch, value: "{other}"}
          - selector:
              name: deliver
              children:
                - give:
                    part: "{fetch}"
                    requested: "{wanted}"
                    speed: "{speed}"
                    halt: "{halt}"
                    drop_off: "{drop_off}"
                    delay: "{delay}"
                    experience: experience
                - sequence:
                    name: fetch_the_right_part       # the person refused the wrong one
                    children:
                      - place: {part: "{fetch}", place: start, speed: 0.6}   # back where it was
                      - give:
                          part: "{wanted}"
                          requested: "{wanted}"
                          speed: "{speed}"
                          halt: "{halt}"
                          drop_off: "{drop_off}"
                          delay: "{delay}"
                          experience: recovered
          - react: {experience: "{experience}", emotion: emotion}
          - reward:
              signal: "{emotion}"
              observe: {emotion: "{emotion}"}
              # Eq. 1's case of the recognised emotion (hrc.policies.erao.OUTCOME): +1 Reward,
              # 0 Neutral, -1 Penalty; each layer multiplies it by its R[s, a] (reward_table)
              table: {happiness: 1, neutral: 0, surprise: -1, anger: -1, disgust: -1, fear: -1, sadness: -1}
          - append: {key: done, value: "{wanted}"}
