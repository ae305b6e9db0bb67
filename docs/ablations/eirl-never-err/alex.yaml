# Ablation (docs/ablations/README.md): alex without human error: no wrong cards, no stray
# dislikes, no change of mind. Everything else is the shipped profile's.
model: eirl
name: alex
mistake_rate: 0.0
dislike_rate: 0.0
choice_time_s: 4.0
judge_time_s: 1.5
handling:
  heater: [retry, pick_place tray, giveup]
  tray: [retry, pick_place ring, giveup]
  ring: [retry, giveup]
