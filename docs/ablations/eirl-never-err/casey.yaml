# Ablation (docs/ablations/README.md): casey without human error: no wrong cards, no stray
# dislikes, no change of mind. Everything else is the shipped profile's.
model: eirl
name: casey
mistake_rate: 0.0
dislike_rate: 0.0
choice_time_s: 6.0
judge_time_s: 2.0
handling:
  heater: [retry, giveup]
  tray: [retry, giveup]
  ring: [retry, giveup]
