<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="7" failures="0" errors="0" skipped="0">
  <testsuite name="Sample FSAE front left targets" tests="7" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Sample FSAE front left"/>
      <property name="file" value="designs/fsae-front.yaml"/>
      <property name="sha256" value="31e07d234815a76ccda9b144d5a9db4f5aaeae447c92be2dcdd80429f5a97408"/>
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
    <testcase name="wheel_clearance_mm over surface" classname="wishbone.fsae-front.surface">
      <system-out>PASS: found 19.00 … 37.16 mm; required 5.00 … 1000.00 mm; worst 19.00 mm at travel 30.00 mm, rack -30.00 mm</system-out>
    </testcase>
    <testcase name="link_clearance_mm over surface" classname="wishbone.fsae-front.surface">
      <system-out>PASS: found 7.01 … 12.63 mm; required 3.00 … 1000.00 mm; worst 7.01 mm at travel -30.00 mm, rack -30.00 mm</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.fsae-front.travel">
      <system-out>PASS: found 178.51 … 231.34 mm; required 170.00 … 240.00 mm; worst 178.51 mm at travel 30.00 mm, rack 0.00 mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
