# expect: 4:68: unknown value 'kinect_v2' for 'type'; did you mean 'kinect_v
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0], type: kinect_v2}]
