/*
 * The process-wide instance table of the STI plugin: IDTYRE -> tyre instance.
 *
 * Why global state here (and only here): the STI tyre subroutine is called with a tyre id
 * and host-owned arrays, never with a handle of ours, so the model of each tyre has to be
 * found from its id. Everything else in rotyre lives in handles (docs/architecture.md).
 *
 * Locking: `table_mu` guards the table itself (lookup, insert, remove); each instance has
 * its own mutex, held while a call works on that tyre. Lock order is always table, then
 * instance: acquire locks the instance before it lets go of the table, and remove takes
 * the instance lock (waiting for a running call to end) before it unlinks and frees it, so
 * no thread ever waits on a mutex that is freed. Calls for different tyre ids run in
 * parallel; calls for one id are serialised (a host that overlaps them also blocks other
 * tyres' lookups for as long as the first call runs).
 *
 * At library unload (dlclose, process exit) whatever the host did not end with JOBFLG 99 is
 * freed.
 */
#include <stdlib.h>
#include <string.h>

#include "sti_internal.h"

static pthread_mutex_t table_mu = PTHREAD_MUTEX_INITIALIZER;
static sti_instance **table = NULL;
static int table_n = 0, table_cap = 0;

static void instance_destroy(sti_instance *inst)
{
    sti_engine_free(inst);
    rotyre_road_free(inst->road);
    rotyre_tyre_free(inst->tyre);
    pthread_mutex_destroy(&inst->mu);
    free(inst);
}

static int find(int id)
{
    for (int i = 0; i < table_n; ++i)
        if (table[i]->id == id) return i;
    return -1;
}

sti_instance *sti_table_acquire(int id, int create)
{
    pthread_mutex_lock(&table_mu);
    sti_instance *inst = NULL;
    const int i = find(id);
    if (i >= 0) {
        inst = table[i];
    } else if (create) {
        if (table_n == table_cap) {
            const int cap = table_cap ? 2 * table_cap : 8;
            sti_instance **t = realloc(table, (size_t)cap * sizeof *t);
            if (!t) goto out;
            table = t;
            table_cap = cap;
        }
        inst = calloc(1, sizeof *inst);
        if (!inst) goto out;
        if (pthread_mutex_init(&inst->mu, NULL)) {
            free(inst);
            inst = NULL;
            goto out;
        }
        inst->id = id;
        table[table_n++] = inst;
    }
    if (inst) pthread_mutex_lock(&inst->mu);
out:
    pthread_mutex_unlock(&table_mu);
    return inst;
}

void sti_table_release(sti_instance *inst)
{
    if (inst) pthread_mutex_unlock(&inst->mu);
}

void sti_table_remove(int id)
{
    pthread_mutex_lock(&table_mu);
    const int i = find(id);
    sti_instance *inst = NULL;
    if (i >= 0) {
        inst = table[i];
        pthread_mutex_lock(&inst->mu); /* wait for a call on this tyre to end */
        table[i] = table[--table_n];
        pthread_mutex_unlock(&inst->mu);
    }
    if (table_n == 0) {
        free(table);
        table = NULL;
        table_cap = 0;
    }
    pthread_mutex_unlock(&table_mu);
    if (inst) instance_destroy(inst);
}

int sti_table_count(void)
{
    pthread_mutex_lock(&table_mu);
    const int n = table_n;
    pthread_mutex_unlock(&table_mu);
    return n;
}

__attribute__((destructor)) static void sti_table_unload(void)
{
    pthread_mutex_lock(&table_mu);
    for (int i = 0; i < table_n; ++i) instance_destroy(table[i]);
    free(table);
    table = NULL;
    table_n = table_cap = 0;
    pthread_mutex_unlock(&table_mu);
}
