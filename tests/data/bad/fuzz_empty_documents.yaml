# expect: 4:1: YAML syntax error: this does not continue the document above
# A comma at the top level: yaml-cpp starts an empty document after each following token
# (2 million nodes of them before the node bound; found by the world-loader fuzzer).
, planner: {type: cma, start: [1, 1, 1], goal: [3, ;, 3]
