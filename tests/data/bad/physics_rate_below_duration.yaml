# expect: 3:10: gives less than one step in the run's 1 s; it must be at least 1 / duration = 1 Hz
duration: 1
physics: {rate: 0.3}
arena: {size: [4, 4, 4]}
