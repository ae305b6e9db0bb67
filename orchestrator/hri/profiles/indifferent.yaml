# An indifferent person: wide tolerances for everything; only a wrong part really bothers them.
model: erao
name: indifferent
preferences:
  comfort_speed: 0.7
  speed_tolerance: 0.6
  preferred_reach: 0.08
  reach_tolerance: 0.25
  patience_s: 6.0
  wait_tolerance_s: 6.0
  wrong_part: 1.2
  noise: 0.3
  happy_below: 0.2
  negative_above: 1.2
emotions: {speed: surprise, reach: neutral, wait: sadness, part: disgust}
body: {reach_speed: 0.35, reaction_time_s: 0.3}
