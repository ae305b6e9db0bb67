# A teaching user of the eIRL box assembly (papers/002): retries the heater, skips ahead at the
# tray, and gives up at the ring.
model: eirl
name: emery
mistake_rate: 0.0
choice_time_s: 5.0
judge_time_s: 1.0
handling:
  heater: [retry, pick_place ring, giveup]
  tray: [pick_place ring, giveup]
  ring: [giveup]
by_deviation:
  heater: {unreachable: [pick_place ring, pick_place tray, giveup], object_missing: [pick_place ring, pick_place tray, giveup]}
