<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="4" failures="0" errors="0" skipped="0">
  <testsuite name="Sample FSAE rear left targets" tests="4" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Sample FSAE rear left"/>
      <property name="file" value="designs/fsae-rear.yaml"/>
      <property name="sha256" value="98d9b721a7ea76b2e2928502591a98aef8933a90ca1881983b34e0a3976c5cc8"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.fsae-rear.design">
      <system-out>PASS: found -0.0324 deg/mm; required -0.0400 … -0.0100 deg/mm; worst -0.0324 deg/mm at design</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.fsae-rear.travel">
      <system-out>PASS: found 0.099 … 0.212 deg; required 0.000 … 0.400 deg; worst 0.099 deg at travel -30.00 mm, rack 0.00 mm</system-out>
    </testcase>
    <testcase name="anti_squat_pct over design" classname="wishbone.fsae-rear.design">
      <system-out>PASS: found 26.9 %; required 0.0 … 40.0 %; worst 26.9 % at design</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.fsae-rear.travel">
      <system-out>PASS: found 178.62 … 231.14 mm; required 170.00 … 240.00 mm; worst 178.62 mm at travel 30.00 mm, rack 0.00 mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
