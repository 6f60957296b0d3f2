-- A biological assembly drawn as instances, each copy in its operator's colour, with
-- residue labels. Run it from the repository root:  ferromol run examples/assembly_labels.lua
-- (5I55's assembly 1 is a 20-mer of the four deposited chains.)

mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("Assembly", "::assembly")
mmCreateModule("BallAndStickRenderer", "::repr")
mmCreateModule("Labels", "::labels")
mmCreateCall("StructureCall", "::assembly::input", "::loader::output")
mmCreateCall("StructureCall", "::repr::input", "::assembly::output")
mmCreateCall("StructureCall", "::labels::input", "::assembly::output")
mmCreateCall("SceneCall", "::labels::chain", "::repr::objects")
mmCreateCall("SceneCall", "::view::objects", "::labels::objects")

mmSetParamValue("::loader::filename", "testdata/structures/5i55.cif")
mmSetParamValue("::assembly::id", "1")            -- or asym, unitcell, supercell, symmetry:5
mmSetParamValue("::assembly::color", "operator")
mmSetParamValue("::labels::level", "residue")     -- atom, residue or chain
mmSetParamValue("::labels::selection", "resname MSE")
mmSetParamValue("::labels::units", "pixels")
mmSetParamValue("::labels::size", 14)

print(string.format("assembly 1: %d atoms per copy", mmPull("::assembly::output").atoms))
mmSetFramebufferSize(800, 600)
mmRenderNextFrame()
mmScreenshot("assembly_labels.png")
