"""`mrbench bench`: what the paper experiment costs on this machine, measured on the real
code (`measure`), projected over its real job list (`project`), shown in a table (`table`);
the matmul peak a floor is taken at (`peak`, light: a trial process samples it too, so this
package imports nothing on its own)."""
