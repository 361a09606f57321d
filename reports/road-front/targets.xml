<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="6" failures="0" errors="0" skipped="0">
  <testsuite name="Road car front left (17 in) targets" tests="6" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Road car front left (17 in)"/>
      <property name="file" value="designs/road-front.yaml"/>
      <property name="sha256" value="7dca8423a78f320b7a4416b213ba85fd79c0b1dc2ba6ee385c9a028d4f1abe5a"/>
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
    <testcase name="damper_length_mm over travel" classname="wishbone.road-front.travel">
      <system-out>PASS: found 332.965 … 446.712 mm; required [300, 480] mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
