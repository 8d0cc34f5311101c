# expect: 5:56: unknown key 'orientation' in an obstacle; did you mean 'orientation_deg'?
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: box, size: [1, 1, 1], position: [2, 2, 2], orientation: [0, 0, 45]}
