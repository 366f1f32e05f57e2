<?xml version="1.0" encoding="UTF-8"?>
<!-- OsteoMesh projects: a NAME.osteo folder holding project.json (its "format" is osteomesh-project). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-osteomesh-project">
    <comment>OsteoMesh project</comment>
    <glob pattern="*.osteo"/>
    <magic priority="60">
      <match type="string" value="\"osteomesh-project\"" offset="0:256"/>
    </magic>
    <icon name="osteomesh"/>
  </mime-type>
</mime-info>
