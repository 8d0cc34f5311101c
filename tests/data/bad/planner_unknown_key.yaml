# expect: 4:22: unknown planner key 'vmx'; did you mean 'vmax'?
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, vmx: 2}
