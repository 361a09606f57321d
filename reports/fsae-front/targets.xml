<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="5" failures="0" errors="0" skipped="0">
  <testsuite name="Sample FSAE front left targets" tests="5" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Sample FSAE front left"/>
      <property name="file" value="designs/fsae-front.yaml"/>
      <property name="sha256" value="150712f9b8038ef7561051483acbd77e6c63e9c53ba0e520a2693976c8c80d5a"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.fsae-front.design">
      <system-out>PASS: found -0.0263 deg/mm; required -0.0400 … -0.0100 deg/mm; worst -0.0263 deg/mm at design</system-out>
    </testcase>
    <testcase name="scrub_radius_mm over design" classname="wishbone.fsae-front.design">
      <system-out>PASS: found 30.07 mm; required 0.00 … 40.00 mm; worst 30.07 mm at design</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.fsae-front.travel">
      <system-out>PASS: found -0.024 … 0.000 deg; required -0.100 … 0.100 deg; worst -0.024 deg at travel 30.00 mm, rack 0.00 mm</system-out>
    </testcase>
    <testcase name="max_member_force_n over loads" classname="wishbone.fsae-front.loads">
      <system-out>PASS: found 5314.4 N; required 0.0 … 6000.0 N; worst 5314.4 N in case braking</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.fsae-front.travel">
      <system-out>PASS: found 178.51 … 231.34 mm; required 170.00 … 240.00 mm; worst 178.51 mm at travel 30.00 mm, rack 0.00 mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
