version: 1
include: cycle_b.yaml
root: always_success
