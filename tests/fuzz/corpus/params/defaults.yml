%YAML:1.0
---
# rgbdgmm parameters (--params FILE); every key is optional, missing ones keep these defaults.
learningRate: -1
augmentedDepthScale: 0.031875
colour:
   history: 500
   varThreshold: 16
   varThresholdGen: 9
   backgroundRatio: 0.9
   varInit: 15
   varMin: 4
   varMax: 75
   complexityReductionThreshold: 0.05
   detectShadows: 1
   shadowValue: 127
   shadowThreshold: 0.5
   noiseCoefficient: 0
depth:
   history: 500
   varThreshold: 16
   varThresholdGen: 9
   backgroundRatio: 0.9
   varInit: 400
   varMin: 4
   varMax: 2500
   complexityReductionThreshold: 0.05
   detectShadows: 0
   shadowValue: 127
   shadowThreshold: 0.5
   noiseCoefficient: 1.6e-06
