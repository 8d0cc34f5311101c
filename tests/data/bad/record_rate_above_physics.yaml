# expect: 4:9: the record rate 1000 Hz exceeds the physics rate 240 Hz
duration: 10
arena: {size: [4, 4, 4]}
record: {rate: 1000}
