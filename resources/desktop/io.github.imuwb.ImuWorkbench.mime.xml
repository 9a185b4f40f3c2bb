<?xml version="1.0" encoding="UTF-8"?>
<!-- The IMU Workbench session file (docs/session-format.md): line 1 is "#IMUWB-SESSION 1". -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-imuwb-session">
    <comment>IMU Workbench session</comment>
    <sub-class-of type="text/plain"/>
    <generic-icon name="io.github.imuwb.ImuWorkbench"/>
    <magic priority="80">
      <match type="string" offset="0" value="#IMUWB-SESSION "/>
    </magic>
    <glob pattern="*.imuwb"/>
  </mime-type>
</mime-info>
