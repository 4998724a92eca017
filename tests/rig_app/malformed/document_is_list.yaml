# expect: expected a scenario (a map
- name: c1_landing
- arena: mbzirc2017
