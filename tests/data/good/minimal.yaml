# The fewest keys a world needs; everything else takes its default. No drones is valid.
duration: 5
arena: {size: [4, 3, 2]}
