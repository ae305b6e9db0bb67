# A teaching user of the eIRL box assembly (papers/002): keeps the assembly moving — on any
# deviation the robot should get on with the next part; at the last step, give up.
model: eirl
name: blair
mistake_rate: 0.0
choice_time_s: 3.0
judge_time_s: 1.0
handling:
  heater: [pick_place tray, pick_place ring, giveup]
  tray: [pick_place ring, giveup]
  ring: [giveup]
