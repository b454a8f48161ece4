<?xml version="1.0"?>
<opencv_storage>
<learningRate>-1</learningRate>
<colour>
  <history>500</history>
  <backgroundRatio>0.8</backgroundRatio>
  <complexityReductionThreshold>0.05</complexityReductionThreshold>
  <detectShadows>1</detectShadows>
  <shadowThreshold>0.6</shadowThreshold></colour>
<depth>
  <varThresholdGen>9.</varThresholdGen>
  <history>1000</history></depth>
</opencv_storage>
