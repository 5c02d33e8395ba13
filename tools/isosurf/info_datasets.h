/* info_datasets.h - `isosurf info`'s listing of an HDF5 file's datasets, and of
 * a NetCDF file's or Zarr store's variables (info_variables.c). */
#ifndef ISOSURF_CLI_INFO_DATASETS_H
#define ISOSURF_CLI_INFO_DATASETS_H

#include "inputs.h"
#include "json.h"

typedef struct cli_dataset_list {
    isosurf_dataset_info *items; /* HDF5 */
    isosurf_variable_info *vars; /* NetCDF, Zarr */
    size_t count;                /* of items or vars */
    size_t readable;             /* how many are volumes (or time series) */
    int named;                   /* INPUT, --dataset or --var names one */
    int only_list;               /* nothing to describe: no one volume, or a time
                                    series without --time */
    const char *format;          /* "hdf5", "netcdf" or "zarr" */
} cli_dataset_list;

/* The datasets of INPUT when it is an HDF5 file, its variables when it is
 * NetCDF or Zarr (count 0 otherwise). Returns 0, or CLI_FAIL after printing. */
int cli_datasets_load(const char *spec, const cli_input_options *o, cli_dataset_list *l);
void cli_datasets_print(const cli_dataset_list *l);
/* "datasets": [...] (or "variables") into an open JSON object. */
void cli_datasets_json(cli_json *j, const cli_dataset_list *l);
void cli_datasets_free(cli_dataset_list *l);

/* info_variables.c: the NetCDF/Zarr side of the above. */
int cli_variables_load(const char *spec, const cli_input_options *o, cli_dataset_list *l);
void cli_variables_print(const cli_dataset_list *l);
void cli_variables_json(cli_json *j, const cli_dataset_list *l);

#endif
