<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="LaminatedGlass" guid="{7c1e5b1a-9f0e-4d3a-8c55-2a6f3e0b1d06}" description="Laminated glass under impact: four-point combined DE/FE model of Xu &amp; Zang (2014)" generationTool="laminated-glass 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="LaminatedGlass" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="1/mm"><BaseUnit m="-1" factor="1000"/></Unit>
    <Unit name="byte"><BaseUnit/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: wrong calls, invalid values, steps refused (fmi2Error)"/>
    <Category name="logStatusWarning" description="Warnings: a costly scene, a scene that cannot crack, inconsistent motion inputs, a field output frame not written; the call itself returns fmi2OK"/>
    <Category name="logStatusDiscard" description="Steps that could not be completed: do_step_time_limit reached, a diverged solution (fmi2Discard)"/>
    <Category name="logStatusFatal" description="Internal errors (fmi2Fatal): the instance can only be freed"/>
    <Category name="logEvents" description="Instance life cycle and communication steps (debug)"/>
    <Category name="logProgress" description="Progress of a long fmi2DoStep, every 2 s of wall time (debug)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.005" stepSize="1e-05"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="scene" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="Scene preset (three_point_bending, three_point_bending_fracture, laminated_beam, cantilever, windshield_headform, headform_certification, headform_certification_child) or a scene file (.toml), absolute or relative to resources/ (which holds the presets as files)">
      <String start="three_point_bending"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="input_mode" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="0: the scene's input_mode (3 for the default scene, 1 for the cantilever); 1 force: impactor_force acts over the load patch; 2 motion: the rigid impactor follows impactor_position and impactor_velocity; 3 free: the impactor is integrated from impactor_mass and impactor_initial_velocity, impactor_force acting on it too">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="impactor_force" valueReference="0" causality="input" variability="continuous" description="y-force: on the load patch (force mode) or on the impactor (free mode); negative pushes down">
      <Real unit="N" min="-1000000000" max="1000000000" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="impactor_position" valueReference="1" causality="input" variability="continuous" description="y-displacement of the impactor from its start position (motion mode)">
      <Real unit="m" min="-10" max="10" start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="impactor_velocity" valueReference="2" causality="input" variability="continuous" description="y-velocity of the impactor (motion mode)">
      <Real unit="m/s" min="-10000" max="10000" start="0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="contact_force" valueReference="3" causality="output" variability="continuous" initial="calculated" description="y-force the glass exerts on the impactor (positive pushes it up)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="deflection" valueReference="4" causality="output" variability="continuous" initial="calculated" description="y-displacement of the scene's probe point (negative = downward)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="crack" valueReference="0" causality="output" variability="discrete" initial="calculated" description="true once any glass bond has left the intact (connective) state or an FE glass face has cracked">
      <Boolean/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="impact_over" valueReference="2" causality="output" variability="discrete" initial="calculated" description="true once the impactor moves away from the glass and has touched nothing for 1 ms (the whole pulse is in the HIC from then on: a scene with end_at_separation ends its stand-alone run there)">
      <Boolean/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="crack_time" valueReference="5" causality="output" variability="continuous" initial="calculated" description="time at which crack first became true, in FMI time (startTime must be &gt;= 0); -1 before that">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="cracked_plies" valueReference="1" causality="output" variability="discrete" initial="calculated" description="number of glass plies with at least one fully broken bond or cracked FE face">
      <Integer/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="broken_bonds" valueReference="2" causality="output" variability="discrete" initial="calculated" description="number of fully broken DE bonds">
      <Integer/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="crack_radius" valueReference="35" causality="output" variability="continuous" initial="calculated" description="largest in-plane distance from the impact point to a broken DE bond or a cracked FE glass face (0 before any)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="cracked_area" valueReference="36" causality="output" variability="continuous" initial="calculated" description="crack surface: the cracked FE glass faces' area and the broken DE bonds' (their equivalent areas over 2.2, a fully broken lattice plane counting its area)">
      <Real unit="m2"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="de_radius" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="DE sphere radius r (cell and FE size 2r); overrides the scene's">
      <Real unit="m" start="0.0005"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="penalty_scale" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="gamma of Eq. (17) per mm: alpha = gamma K / 1 mm; overrides the scene's (presets: 0.1, converged and nearly step-neutral; the paper's 0.015 and 0.013 reproduce its runs)">
      <Real unit="1/mm" start="0.1"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="coupling" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="DE/FE coupling: four_point or surface_center; when not set, the scene's (four_point for every preset)">
      <String start="four_point"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="fracture" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="cohesive fracture of the DE bonds (Eq. 3-7, with contact of fragments) or elastic bonds only; when not set, the scene's own setting applies (the start value is the default scene's)">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="seed" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="seed of the glass's random strengths (a scene's fracture.surface_strength, windshield_headform's: a Weibull law per ply face drawn per DE bond and FE face, docs/glass-strength.md): the same seed gives the same run bit for bit on any thread count; -1: the scene's fracture.seed (0 for every preset)">
      <Integer min="-1" max="2147483647" start="-1"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="de_zone" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="where glass is DE: scene (the scene's zone), none (FE only), whole (DE only) or auto (a box around the impact point, one thickness beyond the footprint)">
      <String start="scene"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="field_output_directory" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="directory for VTK frames (DEs with Eq. 9 stress, bonds, FE mesh), written at communication points; empty: the scene's field output (none for the presets)">
      <String start=""/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="field_output_interval" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="simulated time between VTK frames; 0: the scene's (1e-5 s if the scene has no field output)">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="impactor_mass" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="rigid impactor mass; overrides the scene's">
      <Real unit="kg" start="0.125"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="impactor_initial_velocity" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="impactor y-velocity at t = 0 (negative = downward); overrides the scene's">
      <Real unit="m/s" start="-1"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="time_step_safety" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="the internal step as a fraction of the stability limit 2 / omega_max measured at initialisation (Lanczos, capped by a Gershgorin bound), in (0, 1]; overrides the scene's (presets: 0.9, 0.5 with fracture)">
      <Real max="1" start="0.9"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="do_step_time_limit" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="wall-clock limit of one fmi2DoStep: reached, the step stops at the last internal step (fmi2Discard, fmi2LastSuccessfulTime); 0: no limit (progress is logged every 2 s in category logProgress)">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="max_internal_steps" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="the most internal steps one fmi2DoStep may take: a longer communication step is refused before it starts (fmi2Error, nothing computed); 0: no limit">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="multi_rate" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="0: the scene's multi_rate.max_ratio (presets: 1); 1: one step for the whole model; 2..16: the largest ratio of the FE far field's step (hexahedra with nothing but hexahedra on their nodes) to the fine step, taken as far as the hexahedra's own stability limit allows (the impulse method: symplectic, momentum exact)">
      <Integer min="0" max="16" start="0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="step_ratio" valueReference="6" causality="output" variability="discrete" initial="calculated" description="fine steps per step of the FE far field (1: one step for the whole model); stable_time_step is the fine step">
      <Integer/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="internal_steps" valueReference="7" causality="output" variability="discrete" initial="calculated" description="internal (fine) steps taken since the start, the work behind the outputs: wall time per step x this is the run's cost (saturates at 2147483647)">
      <Integer/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="threads" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="worker threads of this instance, started at initialisation and joined by fmi2FreeInstance; 0: the cores available (or the environment's LAMINATED_GLASS_THREADS, 1-256); 1 for sweeps that run many instances side by side; results are bit-identical for every count (at most 256)">
      <Integer min="0" max="256" start="0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="memory_limit" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="a scene whose model would need more memory is refused at initialisation with the estimate; 0: a quarter of the machine's physical memory">
      <Real unit="byte" min="0" start="0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="accuracy" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="draft, balanced or converged: a measured point of the accuracy-cost front (docs/accuracy-cost.md): the scene's resolution lengths (DE radius, FE sizes) at 2, 1 or 1/2 times balanced's (the presets' r = 0.5 mm), a scene file's fields taken as its own level's; the explicit parameters (de_radius, ...) are applied after the level and win; when not set, the scene's level (balanced for every preset)">
      <String start="balanced"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="estimated_cost" valueReference="23" causality="output" variability="continuous" initial="calculated" description="wall seconds per simulated second on one core, estimated at initialisation from the element counts, the step and measured kernel costs (a scene above 1e5 is warned of, at fmi2OK)">
      <Real/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="von_mises_stress" valueReference="10" causality="output" variability="continuous" initial="calculated" description="von Mises stress of the scene's stress-probe cell (Eq. 9 for a DE)">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="max_principal_stress" valueReference="11" causality="output" variability="continuous" initial="calculated" description="largest principal stress of the stress-probe cell">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="kinetic_energy" valueReference="12" causality="output" variability="continuous" initial="calculated" description="kinetic energy (translation and DE rotation; the impactor unless prescribed)">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="elastic_energy" valueReference="13" causality="output" variability="continuous" initial="calculated" description="elastic energy of hexahedra, bonds (incl. the recoverable cohesive part), links and contacts">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="external_work" valueReference="14" causality="output" variability="continuous" initial="calculated" description="work done by the inputs on the model">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="energy_balance" valueReference="15" causality="output" variability="continuous" initial="calculated" description="kinetic + elastic - external work + damping + fracture_energy: constant in a correct run">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="stable_time_step" valueReference="16" causality="output" variability="continuous" initial="calculated" description="internal step: time_step_safety x the measured stability limit 2 / omega_max">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="fracture_energy" valueReference="19" causality="output" variability="continuous" initial="calculated" description="energy dissipated by fracture: connective bond energy at onset and irrecoverable cohesive work (Eq. 3-7)">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="impactor_displacement" valueReference="17" causality="output" variability="continuous" initial="calculated" description="y-displacement of the impactor from its start position">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="contact_force_x" valueReference="24" causality="output" variability="continuous" initial="calculated" description="x-force the glass exerts on the impactor (a sphere's; 0 for a block)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="contact_force_z" valueReference="25" causality="output" variability="continuous" initial="calculated" description="z-force the glass exerts on the impactor (a sphere's; 0 for a block)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="impactor_displacement_x" valueReference="26" causality="output" variability="continuous" initial="calculated" description="x-displacement of the impactor from its start position (a sphere moves in x, y and z)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="impactor_displacement_z" valueReference="27" causality="output" variability="continuous" initial="calculated" description="z-displacement of the impactor from its start position">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="impactor_acceleration" valueReference="28" causality="output" variability="continuous" initial="calculated" description="y-acceleration of the impactor, unfiltered, at the instant of contact_force (positive = up, the glass decelerating a falling head): contact_force (free mode: plus impactor_force) over impactor_mass; force mode: -impactor_force over the scene's impactor mass; 0 without an impactor">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="mean_contact_force" valueReference="32" causality="output" variability="continuous" initial="calculated" description="mean y-force of the glass on the impactor over the last communication step: its impulse (the contact forces times the scheme's kicks) over the step's length; the momentum-exact force for a partner that holds its force input over a step (0 before the first step)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="hic15" valueReference="29" causality="output" variability="continuous" initial="calculated" description="head injury criterion of the impactor's resultant acceleration (in g) over the record so far (filtered as a record ending now: later samples may still change its last ~4 ms), sampled at the scene's hic.sample_rate (1e5 Hz) at every internal step and filtered CFC 1000 (SAE J211-1 / ISO 6487, phaseless), over windows up to the scene's hic.window (15 ms); 0 without an impactor or before contact">
      <Real/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="hic_t1" valueReference="30" causality="output" variability="continuous" initial="calculated" description="start of the window of hic15, FMI time; -1 while hic15 is 0">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="hic_t2" valueReference="31" causality="output" variability="continuous" initial="calculated" description="end of the window of hic15, FMI time; -1 while hic15 is 0">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="peak_head_acceleration" valueReference="33" causality="output" variability="continuous" initial="calculated" description="largest resultant of the impactor's acceleration channel so far, filtered CFC 1000 as hic15's (the figure of a headform's certification drop: divide by 9.80665 for g; filtered as a record ending now, so its last ~4 ms may still change); 0 without an impactor or before contact">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="peak_head_acceleration_time" valueReference="34" causality="output" variability="continuous" initial="calculated" description="time of peak_head_acceleration (its sample's centre), FMI time; -1 while it is 0">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="7" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="8" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="9" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="10" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="11" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="12" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="13" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="14" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="29" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="30" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="34" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="35" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="36" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="37" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="38" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="39" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="40" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="41" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="42" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="43" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="44" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="45" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="46" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="47" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="48" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="49" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="50" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="51" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="52" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="53" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
      <Unknown index="54" dependencies="1 2 15 16 17 18 19 20 23 24 25 28 33"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
