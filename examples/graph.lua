-- A first ferromol project: load a structure, select atoms, pull the result.
-- Run it from the repository root:  ferromol run examples/graph.lua

mmCreateModule("StructureLoader", "::loader")
mmCreateModule("AtomSelection", "::calpha")
mmCreateCall("StructureCall", "::calpha::input", "::loader::output")

mmSetParamValue("::loader::filename", "testdata/structures/1hvr.pdb")
mmSetParamValue("::calpha::selection", "protein and name CA")

local all = mmPull("::loader::output")
local ca = mmPull("::calpha::output")
print(string.format("%s: %d atoms, %d residues, %d chains, %d bonds",
    mmGetParamValue("::loader::filename"), all.atoms, all.residues, all.chains, all.bonds))
print(string.format("selection '%s': %d atoms in %d residues",
    mmGetParamValue("::calpha::selection"), ca.atoms, ca.residues))
