base: /dev/zero
axes:
  - {key: law.r, values: [1, 2]}
