# expect: 4:11: missing required key 'position' in a sensor
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, look_at: [2, 2, 0]}]
