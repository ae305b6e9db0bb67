version: 2
name: future
root: always_success
