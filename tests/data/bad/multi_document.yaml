# expect: 4:1: a second YAML document starts here (after '---')
duration: 1
arena: {size: [4, 4, 4]}
---
duration: -5
