version: 1
name: box_assembly
description: >
  The eIRL paper's box assembly (Fig. 5): the person puts the base into the box (only they can:
  it is heavy; the robot waits, watching it happen), then the robot picks and places the heater,
  the tray and the ring into the box. Each robot step is wrapped in a recover node: when it
  fails with a deviation (a part out of reach, taken away, a grasp that slips), the robot
  proposes the handling actions feasible now — retry (only while the part is there and within
  reach), pick & place another part that is left and reachable, give up — asks the participant
  which one while the step's one deviation Q-vector knows nothing (kind: eirl, papers/002
  Fig. 3), and then does what it was taught; the participant likes or dislikes it, and the
  vector learns from that.
  Each step's deviation is injected physically just before the robot starts that step (a
  deviation of a_ti happens while a_ti is executed; a part assembled already is left alone):
  --set deviation_chance=0.3 draws them at random (seeded), --set 'deviation_plan={heater:
  out_of_reach}' forces one.
scene: box_assembly
participant: alex

blackboard:
  deviation_chance: 0.0                        # each robot step's part gets a deviation with this chance
  deviation_kinds: [slip, out_of_reach, taken]
  deviation_plan: {}                           # forced deviations: part -> kind

knowledge:
  relations:                                   # <Agent, Property, Target>, in the optimal order
    - [person, pick_place, base]               # step 1: only the person can
    - [robot, pick_place, heater]              # step 2
    - [robot, pick_place, tray]                # step 3
    - [robot, pick_place, ring]                # step 4
  places: {base: place_box, heater: place_heater, tray: place_tray, ring: place_ring}

policies:
  deviations: {kind: eirl, r_max: 1.0}

subtrees:
  pick_place:
    doc: The robot picks a part from the table and places it in the box.
    ports:
      part: {type: string, doc: the part}
      place: {type: string, doc: its place in the box}
    root:
      sequence:
        - pick: {part: "{part}", speed: 0.6}
        - place: {part: "{part}", place: "{place}", speed: 0.6}

root:
  sequence:
    name: box_assembly
    children:
      - person_place: {part: base, place: place_box}
      - deviate:
          parts: [heater]
          chance: "{deviation_chance}"
          kinds: "{deviation_kinds}"
          plan: "{deviation_plan}"
          leave_on: [place_heater]
      - recover:
          step: heater
          policy: deviations
          child: {pick_place: {part: heater, place: place_heater}}
      - deviate:
          parts: [tray]
          chance: "{deviation_chance}"
          kinds: "{deviation_kinds}"
          plan: "{deviation_plan}"
          leave_on: [place_tray]
      - recover:
          step: tray
          policy: deviations
          child: {pick_place: {part: tray, place: place_tray}}
      - deviate:
          parts: [ring]
          chance: "{deviation_chance}"
          kinds: "{deviation_kinds}"
          plan: "{deviation_plan}"
          leave_on: [place_ring]
      - recover:
          step: ring
          policy: deviations
          child: {pick_place: {part: ring, place: place_ring}}
      - go_home: {speed: 0.6}
