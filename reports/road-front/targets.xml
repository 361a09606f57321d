<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="7" failures="0" errors="0" skipped="0">
  <testsuite name="Road car front left (17 in) targets" tests="7" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Road car front left (17 in)"/>
      <property name="file" value="designs/road-front.yaml"/>
      <property name="sha256" value="c5255f8b8f9960e02ae7aeccb4f9e7b69a3047e3b80a17ebbaab0c74f65928b4"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.road-front.design">
      <system-out>PASS: found -0.00794361 deg/mm; required [-0.03, -0.005] deg/mm</system-out>
    </testcase>
    <testcase name="scrub_radius_mm over design" classname="wishbone.road-front.design">
      <system-out>PASS: found 40.5487 mm; required [-10, 60] mm</system-out>
    </testcase>
    <testcase name="kpi_deg over design" classname="wishbone.road-front.design">
      <system-out>PASS: found 5.7928 deg; required [5, 15] deg</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.road-front.travel">
      <system-out>PASS: found 0.0423171 … 0.43028 deg; required [-0.5, 0.5] deg</system-out>
    </testcase>
    <testcase name="motion_ratio over travel" classname="wishbone.road-front.travel">
      <system-out>PASS: found 0.74546 … 0.772458; required [0.7, 0.85]</system-out>
    </testcase>
    <testcase name="max_pickup_force_n over loads" classname="wishbone.road-front.loads">
      <system-out>PASS: found 15827.6 N; required [0, 18000] N</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.road-front.travel">
      <system-out>PASS: found 332.965 … 446.712 mm; required [300, 480] mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
