# Ablation (docs/ablations/README.md): emery without human error: no wrong cards, no stray
# dislikes, no change of mind. Everything else is the shipped profile's.
model: eirl
name: emery
mistake_rate: 0.0
dislike_rate: 0.0
choice_time_s: 5.0
judge_time_s: 1.0
handling:
  heater: [retry, pick_place ring, pick_place tray, giveup]
  tray: [pick_place ring, giveup]
  ring: [giveup]
