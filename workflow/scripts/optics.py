"""rule optics: results/<study>/optics.nc (sphablate.materials.tables.optics_table)."""

from sphablate import materials
from sphablate.io import write_netcdf_atomic
from sphablate.materials.tables import optics_table

material = materials.load(snakemake.params.material)  # noqa: F821 (snakemake object)
table = optics_table(material, wavelengths_nm=tuple(snakemake.params.wavelengths_nm))  # noqa: F821
write_netcdf_atomic(table, snakemake.output[0])  # noqa: F821
with open(snakemake.log[0], "w") as log:  # noqa: F821
    log.write(f"{table}\n")
