-- Representations in a project: what `ferromol render 1hvr.pdb --repr cartoon:protein
-- --repr ball-and-stick:"hetero and not water" --color secondary-structure` builds, plus
-- per-selection style overrides. Each renderer has its own selection, colour theme
-- (`color::theme`), size theme (`size::theme`, sphere representations) and `style::*`
-- overrides; renderers chain into one view.
-- Run it from the repository root:  ferromol render examples/representations.lua -o reprs.png

mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmSetParamValue("::loader::filename", "testdata/structures/1hvr.pdb")

-- The protein as a cartoon coloured by secondary structure.
mmCreateModule("CartoonRenderer", "::cartoon")
mmCreateCall("StructureCall", "::cartoon::input", "::loader::output")
mmSetParamValue("::cartoon::selection", "protein")
mmSetParamValue("::cartoon::color::theme", "secondary-structure")
-- The flaps over the active site (residues 43-58 of both chains) painted over the theme.
mmSetParamValue("::cartoon::overpaint::selection", "resid 43 to 58")
mmSetParamValue("::cartoon::overpaint::color", "#00A0FF")

-- The inhibitor as ball-and-stick, element colours, slightly glowing.
mmCreateModule("BallAndStickRenderer", "::ligand")
mmCreateCall("StructureCall", "::ligand::input", "::loader::output")
mmSetParamValue("::ligand::selection", "hetero and not water")
mmSetParamValue("::ligand::color::theme", "element")
mmSetParamValue("::ligand::style::emissive", 0.2)

-- The residues near the inhibitor as thin lines, coloured by hydrophobicity.
mmCreateModule("LinesRenderer", "::pocket")
mmCreateCall("StructureCall", "::pocket::input", "::loader::output")
mmSetParamValue("::pocket::selection", "protein and same residue as within 4 of resname XK2")
mmSetParamValue("::pocket::color::theme", "hydrophobicity")

-- Chain the renderers (MegaMol style) into the view.
mmCreateCall("SceneCall", "::view::objects", "::cartoon::objects")
mmCreateCall("SceneCall", "::cartoon::chain", "::ligand::objects")
mmCreateCall("SceneCall", "::ligand::chain", "::pocket::objects")

mmSetParamValue("::view::width", 800)
mmSetParamValue("::view::height", 600)
