<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="4" failures="0" errors="0" skipped="0">
  <testsuite name="Sample FSAE front left targets" tests="4" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Sample FSAE front left"/>
      <property name="file" value="designs/fsae-front.yaml"/>
      <property name="sha256" value="bf2e770d32680046473a9620d0722d1de8fd4fb5359a34081f2ff7d992826c29"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.fsae-front.design">
      <system-out>PASS: found -0.0262765 deg/mm; required [-0.04, -0.01] deg/mm</system-out>
    </testcase>
    <testcase name="scrub_radius_mm over design" classname="wishbone.fsae-front.design">
      <system-out>PASS: found 30.0664 mm; required [0, 40] mm</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.fsae-front.travel">
      <system-out>PASS: found -0.0240769 … 0.000246031 deg; required [-0.1, 0.1] deg</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.fsae-front.travel">
      <system-out>PASS: found 178.513 … 231.335 mm; required [170, 240] mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
