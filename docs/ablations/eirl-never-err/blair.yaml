# Ablation (docs/ablations/README.md): blair without human error: no wrong cards, no stray
# dislikes, no change of mind. Everything else is the shipped profile's.
model: eirl
name: blair
mistake_rate: 0.0
dislike_rate: 0.0
choice_time_s: 3.0
judge_time_s: 1.0
handling:
  heater: [pick_place tray, pick_place ring, giveup]
  tray: [pick_place ring, giveup]
  ring: [giveup]
