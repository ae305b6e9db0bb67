# A scripted person (docs/participants.md, "A scripted participant") for
# trees/hand_over_until_done.yaml: they need the birdhouse parts in their own order and refuse
# any other part the robot holds out. Not any paper's participant and calibrated to none: the
# values were chosen, before any run, to make the tree meet two refusals on its way.
model: scripted
name: picky
asks_for: [roof_left, base, front_panel]   # not the robot's order: two refusals on the way
accepts: requested
emotion:
  rules:
    - {when: {right_part: false}, feel: surprise}
    - {when: {peak_tool_speed: {above: 0.5}}, feel: fear}
  otherwise: happiness
