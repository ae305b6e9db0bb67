# A teaching user of the eIRL box assembly (papers/002): tries again whatever went wrong, and
# only moves on to another part when the one it wanted is out of reach or gone.
model: eirl
name: alex
mistake_rate: 0.0
choice_time_s: 4.0
judge_time_s: 1.5
handling:
  heater: [retry, pick_place tray, giveup]
  tray: [retry, pick_place ring, giveup]
  ring: [retry, giveup]
by_deviation:
  heater: {unreachable: [pick_place tray, giveup], object_missing: [pick_place tray, giveup]}
  tray: {unreachable: [pick_place ring, giveup], object_missing: [pick_place ring, giveup]}
  ring: {unreachable: [giveup], object_missing: [giveup]}
