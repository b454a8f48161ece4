<?xml version="1.0"?>
<opencv_storage>
<depth_unit_mm>1.</depth_unit_mm>
<depth>
  <width>320</width>
  <height>240</height>
  <fx>2.6250000000000000e+02</fx>
  <fy>2.6250000000000000e+02</fy>
  <cx>1.5950000000000000e+02</cx>
  <cy>1.1950000000000000e+02</cy>
  <k1>0.</k1>
  <k2>0.</k2>
  <p1>0.</p1>
  <p2>0.</p2>
  <k3>0.</k3></depth>
<colour>
  <width>320</width>
  <height>240</height>
  <fx>2.6250000000000000e+02</fx>
  <fy>2.6250000000000000e+02</fy>
  <cx>1.5950000000000000e+02</cx>
  <cy>1.1950000000000000e+02</cy>
  <k1>0.</k1>
  <k2>0.</k2>
  <p1>0.</p1>
  <p2>0.</p2>
  <k3>0.</k3></colour>
<rotation type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1. 0. 0. 0. 1. 0. 0. 0. 1.</data></rotation>
<translation type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    0. 0. 0.</data></translation>
</opencv_storage>
