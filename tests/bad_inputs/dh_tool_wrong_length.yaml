# expect: FILE:6: tool.xyz: expected a list of 3 entries, found 2
name: arm
convention: standard
joints:
  - {name: j1, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [-pi, pi]}
tool: {xyz: [0, 0]}
