/* memory_limit.c - see memory_limit.h. */
#include "memory_limit.h"

#include <isosurf.h>

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

int cli_parse_size(const char *s, size_t *out)
{
    if (!s || !isdigit((unsigned char)s[0]))
        return 0;
    char *end;
    double v = strtod(s, &end);
    double unit = 1;
    const char *units = "KMGTP";
    const char *u = *end ? strchr(units, toupper((unsigned char)*end)) : NULL;
    if (*end && u) {
        unit = pow(1024.0, (double)(u - units + 1));
        end++;
        if (strcasecmp(end, "iB") == 0 || strcasecmp(end, "B") == 0)
            end += strlen(end);
    } else if (strcasecmp(end, "B") == 0) {
        end++;
    }
    if (*end || !isfinite(v) || v * unit < 1 || v * unit >= 18446744073709551615.0)
        return 0;
    *out = (size_t)(v * unit);
    return 1;
}

size_t cli_available_memory(void)
{
    FILE *fp = fopen("/proc/meminfo", "r");
    if (!fp)
        return 0;
    char line[256];
    unsigned long long kib = 0;
    int found = 0;
    while (!found && fgets(line, sizeof line, fp))
        found = sscanf(line, "MemAvailable: %llu kB", &kib) == 1;
    fclose(fp);
    if (!found || kib == 0 || kib > SIZE_MAX / 1024)
        return 0;
    return (size_t)kib * 1024;
}

void cli_memory_hint(size_t limit, int from_option, size_t volume_bytes)
{
    char b[32], v[32];
    fprintf(stderr, "isosurf: the memory limit is %s%s", isosurf_format_bytes(limit, b),
            from_option ? " (--max-memory)" : ", the available memory (MemAvailable)");
    if (volume_bytes)
        fprintf(stderr, ", of which the volume's samples take %s",
                isosurf_format_bytes(volume_bytes, v));
    fprintf(stderr, "; set it with --max-memory SIZE (e.g. 16G)\n");
}

static isosurf_memory_budget budget;
static int budget_started, budget_from_option;
static size_t budget_limit, budget_volume;

void cli_memory_budget_start(size_t limit, int from_option, size_t volume_bytes)
{
    isosurf_memory_budget_init(&budget, !limit ? 0 : limit > volume_bytes ? limit - volume_bytes : 1);
    /* Freed mappings the library keeps for reuse are memory the budget no
     * longer counts: under a limit the user set, keep none. */
    if (from_option)
        isosurf_set_mapping_cache(0);
    budget_started = 1;
    budget_from_option = from_option;
    budget_limit = limit;
    budget_volume = volume_bytes;
}

void cli_memory_budget_enforce(int on)
{
    static size_t kept;
    if (!on && budget.limit) {
        kept = budget.limit;
        budget.limit = 0;
    } else if (on && kept) {
        budget.limit = kept;
        kept = 0;
    }
}

const isosurf_allocator *cli_memory_allocator(void)
{
    return budget_started ? &budget.allocator : NULL;
}

int cli_memory_budget_refused(const char *what, const char *message)
{
    if (!budget_started || !budget.refused)
        return 0;
    char held[32], asked[32];
    fprintf(stderr, "isosurf: %s: %s: the memory limit is reached: %s held and %s more asked for\n",
            what, message, isosurf_format_bytes(budget.refused_used, held),
            isosurf_format_bytes(budget.refused, asked));
    cli_memory_hint(budget_limit, budget_from_option, budget_volume);
    budget.refused = 0;
    return 1;
}
