<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="3" failures="0" errors="0" skipped="0">
  <testsuite name="Sample FSAE rear left targets" tests="3" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Sample FSAE rear left"/>
      <property name="file" value="designs/fsae-rear.yaml"/>
      <property name="sha256" value="2fbcc2806d23753497d100a4adab755c6e49c0f6b7d7a2d753b2f01b1498e7b7"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.fsae-rear.design">
      <system-out>PASS: found -0.0324485 deg/mm; required [-0.04, -0.01] deg/mm</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.fsae-rear.travel">
      <system-out>PASS: found 0.098935 … 0.211593 deg; required [0, 0.4] deg</system-out>
    </testcase>
    <testcase name="anti_squat_pct over design" classname="wishbone.fsae-rear.design">
      <system-out>PASS: found 26.9032 %; required [0, 40] %</system-out>
    </testcase>
  </testsuite>
</testsuites>
