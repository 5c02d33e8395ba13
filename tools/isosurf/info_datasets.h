/* info_datasets.h - `isosurf info`'s listing of an HDF5 file's datasets. */
#ifndef ISOSURF_CLI_INFO_DATASETS_H
#define ISOSURF_CLI_INFO_DATASETS_H

#include "inputs.h"
#include "json.h"

typedef struct cli_dataset_list {
    isosurf_dataset_info *items;
    size_t count;
    size_t readable; /* how many are volumes */
    int named;       /* INPUT or --dataset names one */
} cli_dataset_list;

/* The datasets of INPUT when it is an HDF5 file (count 0 otherwise).
 * Returns 0, or CLI_FAIL after printing. */
int cli_datasets_load(const char *spec, const cli_input_options *o, cli_dataset_list *l);
void cli_datasets_print(const cli_dataset_list *l);
/* "datasets": [...] into an open JSON object. */
void cli_datasets_json(cli_json *j, const cli_dataset_list *l);
void cli_datasets_free(cli_dataset_list *l);

#endif
