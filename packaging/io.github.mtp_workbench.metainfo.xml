<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.mtp_workbench</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>GPL-3.0-or-later</project_license>
  <name>MTP Workbench</name>
  <summary>Vision-based XY-theta positioning through a dynamic LCD target</summary>
  <description>
    <p>MTP Workbench measures the pose of a target shown on an LCD fixed to a moving stage from every
    camera frame with sub-pixel resolution, and closes a 1 kHz position loop through that measurement
    with a Smith predictor. It runs trajectories, calibrations and measurement reports, on hardware or
    on its built-in simulation.</p>
  </description>
  <launchable type="desktop-id">mtp-workbench.desktop</launchable>
  <categories><category>Science</category><category>Engineering</category></categories>
  <provides><binary>mtp-workbench</binary><binary>mtp</binary></provides>
</component>
