<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <!-- Match Interface: hexdual::match_interface (Staten, Shepherd, Shimada, Section 4). -->
    <SourceProxy name="MatchInterface" class="vtkHexMatchInterface" label="Match Interface">
      <Documentation
        long_help="Make the non-conforming interface between two hex meshes conforming, and merge them."
        short_help="Match two hex meshes along their touching surfaces.">
        The quads of the two touching surfaces are made identical node for node by changing the
        hex topology next to them (sheet insertion by dicing and pillowing, sheet extraction,
        column collapse; Staten, Shepherd and Shimada, "Mesh matching"), and the two meshes are
        merged into one conforming all-hex mesh. Output cell arrays: block (1 from InputA, 2 from
        InputB), ScaledJacobian, Modified (1 for hexes created or changed by matching) and
        CellEntityIds (the inputs' block ids); field data MatchReport (JSON) and MatchReportText.
        The same as "hexmatch match A B -o OUT" on the command line.
      </Documentation>
      <InputProperty name="InputA" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>The first hex mesh, A (hexahedra; quad cells tag its surfaces through
        CellEntityIds).</Documentation>
      </InputProperty>
      <InputProperty name="InputB" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>The second hex mesh, B, touching A along one surface.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Modify" command="SetModify" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Both"/>
          <Entry value="1" text="A"/>
          <Entry value="2" text="B"/>
        </EnumerationDomain>
        <Documentation>Which meshes matching may change (--modify). With Both, the coarser
        interface receives the insertions; with A or B the other mesh comes through
        untouched.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Depth" command="SetDepth" number_of_elements="1"
                         default_values="2">
        <IntRangeDomain name="range" min="1" max="1000"/>
        <Documentation>Layers of hexes the changes reach, at first (--depth). Sheets are inserted
        this many layers deep; only hexes within Depth + 3 layers of the interface are
        touched.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Retry" command="SetRetry" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>When the interface cannot be matched as asked, try again from the inputs:
        with Both, with only one side changing (a paved one against a mapped one, or, between
        two alike, the finer); then with the depth doubled, up to Max Depth, until the side that
        changes is changed through; then with two, three and four times the derived Gamma; last,
        changed through, without repeating a dice whose copies paired with nothing or were
        extracted again next. The report
        lists every attempt.
        Off: one attempt (the CLI's --no-retry).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaxDepth" command="SetMaxDepth" number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>How deep the changes may reach when the interface cannot be matched at
        Depth (--max-depth): the depth is doubled up to this. 0: no limit, until the side that
        changes is changed through (all its layers), however thick its block.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AcceptableQuality" command="SetAcceptableQuality"
                            number_of_elements="1" default_values="0.3">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>A result whose minimum scaled Jacobian is below this is smoothed again,
        from the snap carried down the layers if that carry was undone, and after plain
        Laplacian sweeps. With Retry: a result still below (and below the input's) does not end
        the retries, nor does one with a looser pairing than asked for below the input's own
        minimum; the best result is kept (--acceptable-quality).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Delta" command="SetDelta" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Chord equality tolerance, a length (Definition 1, --delta). 0: 0.2 h, h
        being the interfaces' mean edge length.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gamma" command="SetGamma" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Relaxed pairing and dicing tolerance, a length (--gamma); chords this close
        are paired by moving nodes. 0: 0.75 h.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Beta" command="SetBeta" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Surface coincidence tolerance, a length (Section 4.1, --beta): how far the
        two interface surfaces may lie apart. 0: 0.1 h of the boundary quads, or, on a curved
        interface where that is too tight, the sum of the two surfaces' sags (how far their flat
        quads leave the curve).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Smooth" command="SetSmooth" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Smooth the changed layers after the operations (off: --no-smooth).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FixOrientation" command="SetFixOrientation"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Re-orient mirrored hexes (all eight corner Jacobians negative: corners
        listed in reversed order) instead of refusing them (--fix-orientation). Hexes that are
        only partly inverted are still refused.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Linear" command="SetLinear"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Take quadratic hexes (20 or 27 nodes, as ParaView reads a second-order
        Exodus or Gmsh model) on their 8 corner nodes instead of refusing them (--linear); their
        other nodes are dropped and the output is linear unless Quadratic is on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Quadratic" command="SetQuadratic"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Output 20-node hexes (QuadraticHexahedron) for a quadratic analysis, a
        node at the middle of each straight edge (--quadratic): the corner nodes come first, as
        in the linear output, and the mid-edge nodes follow.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Hex Mesh"/>
      </Hints>
    </SourceProxy>

    <!-- Hex Sheets: the dual sheets of a hex mesh (Section 2). -->
    <SourceProxy name="HexSheets" class="vtkHexSheets" label="Hex Sheets">
      <Documentation long_help="The sheets of the dual of a hex mesh, per hex."
                     short_help="Colour hexes by their dual sheets.">
        Every hex lies on three sheets of the dual (one per class of its parallel edges): cell
        array sheet (3 components i, j, k), self_intersecting (1 on hexes where a sheet crosses
        itself), self_touching (1 on hexes of a self-touching sheet). Field data: sheets (the
        count), sheet_closed, sheet_self_intersecting, sheet_self_touching (per sheet id). The
        counts are those of "hexmatch info". Quadratic hexes (20 or 27 nodes) are shown on
        their corner nodes, which alone make the dual.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>A hex mesh.</Documentation>
      </InputProperty>
      <IntVectorProperty name="SheetId" command="SetSheetId" number_of_elements="1"
                         default_values="-1">
        <IntRangeDomain name="range" min="-1"/>
        <Documentation>-1: every hex. Otherwise only the hexes of this sheet, as in the paper's
        figures of one sheet.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Hex Mesh"/>
      </Hints>
    </SourceProxy>

    <!-- Interface Chords: the dual of a boundary surface, paired across an interface. -->
    <SourceProxy name="InterfaceChords" class="vtkHexInterfaceChords" label="Interface Chords">
      <Documentation long_help="The chords of a boundary surface as polylines; paired or unpaired with a second mesh."
                     short_help="Show the chords of a boundary surface.">
        A chord is a row of quads of a boundary surface (the dual of the surface's quad mesh);
        each is a polyline through the centroids of its quads, with cell arrays chord, surface,
        side and closed, and with one input sheet. With a second input, the chords of the two
        interface surfaces and how Match Interface pairs them before any operation: paired,
        partner (the other side's chord) and strict (within Delta, Definition 1). Quadratic
        hexes (20 or 27 nodes) are taken on their corner nodes.
      </Documentation>
      <InputProperty name="InputA" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>A hex mesh.</Documentation>
      </InputProperty>
      <InputProperty name="InputB" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional: the mesh on the other side of the interface.</Documentation>
      </InputProperty>
      <IntVectorProperty name="SurfaceA" command="SetSurfaceA" number_of_elements="1"
                         default_values="-1">
        <Documentation>The surface id of InputA whose chords to show; -1: every surface (one
        input), or the interface found automatically (two inputs).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SurfaceB" command="SetSurfaceB" number_of_elements="1"
                         default_values="-1">
        <Documentation>With two inputs, InputB's interface surface; -1: found
        automatically.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Delta" command="SetDelta" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Chord equality tolerance (Definition 1); 0: 0.2 h.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gamma" command="SetGamma" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Relaxed pairing tolerance; 0: 0.75 h.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Hex Mesh"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
