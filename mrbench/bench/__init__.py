"""`mrbench bench`: what the paper experiment costs on this machine, measured on the real
code (`measure`), projected over its real job list (`project`), shown in a table (`table`);
the matmul peak its floor is taken at is `machine.peak`, which every trial samples too."""
