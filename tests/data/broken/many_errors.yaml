version: 1
name: many_errors
blackboard:
  parts: [base, tray]
root:
  sequnce:
    - wait: {seconds: soon}
    - wait: {secs: 1}
    - check: {key: prat, value: base}
    - inverter:
        children: [always_success]
    - for_each:
        items: "{parts}"
        child: always_success
    - timeout:
        seconds: "{limit}"
        child: always_success
    - set: {key: "{ bad }", value: 1}
    - always_success:
        name: twice
    - always_failure:
        name: twice
