# A teaching user of the eIRL box assembly (papers/002): careful — any deviation stops the task
# (the robot goes home), except a grasp that slipped, which may be retried.
model: eirl
name: casey
mistake_rate: 0.0
choice_time_s: 6.0
judge_time_s: 2.0
handling:
  heater: [giveup]
  tray: [giveup]
  ring: [giveup]
by_deviation:
  heater: {grasp_missed: [retry, giveup], grasp_lost: [retry, giveup]}
  tray: {grasp_missed: [retry, giveup], grasp_lost: [retry, giveup]}
  ring: {grasp_missed: [retry, giveup], grasp_lost: [retry, giveup]}
