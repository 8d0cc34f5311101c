# expect: 5:20: camera name 'top' is taken by a built-in camera
duration: 10
arena: {size: [4, 4, 4]}
render:
  cameras: [{name: top, position: [1, 1, 1], look_at: [2, 2, 2]}]
