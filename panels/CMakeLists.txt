# One Dear ImGui panel per file (issue 7: the GUI workbench). Nothing is built
# here yet; the directory is part of the fixed top level.
