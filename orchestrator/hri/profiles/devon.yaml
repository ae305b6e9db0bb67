# A teaching user of the eIRL box assembly (papers/002): wants the small parts in early — the
# ring before the tray whenever the heater step goes wrong; retries the later steps.
model: eirl
name: devon
mistake_rate: 0.0
choice_time_s: 4.0
judge_time_s: 1.5
handling:
  heater: [pick_place ring, pick_place tray, giveup]
  tray: [retry, giveup]
  ring: [retry, giveup]
by_deviation:
  tray: {unreachable: [pick_place ring, giveup], object_missing: [pick_place ring, giveup]}
  ring: {unreachable: [giveup], object_missing: [giveup]}
