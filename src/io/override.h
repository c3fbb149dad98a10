/* override.h — private: `--set KEY=VALUE` overrides, parsed and applied to the YAML tree.
 *
 * KEY is a dotted path with 1-based list indices (`robot.cables[2].E`); VALUE is a YAML flow
 * value (`20`, `[0, 0, 5]`, `{linear: 5}`, `lemniscate`). An override replaces the node at KEY
 * or inserts it, creating missing mappings on the way; a list index beyond the list is an error.
 * Positions of problems: file "--set", line = the override's 1-based number, column within
 * "KEY=VALUE".
 */
#ifndef CDPR_IO_OVERRIDE_H
#define CDPR_IO_OVERRIDE_H

#include "io/io_diag.h"
#include "io/yaml_tree.h"

/** Most segments (keys and indices) in one KEY. */
#define IO_OVERRIDE_MAX_SEGS 32

/** One segment of KEY: a mapping key (index == 0) or a 1-based list index. */
typedef struct io_seg {
    char name[64];
    int index;
    int col; /**< 1-based column of the segment within KEY=VALUE */
} io_seg;

/** One parsed override. */
typedef struct io_override {
    int number;       /**< 1-based position among the overrides */
    int ok;           /**< parsed without problems */
    io_seg segs[IO_OVERRIDE_MAX_SEGS];
    int n_segs;
    char key[IO_PATH_MAX]; /**< KEY as written */
    ynode *value;     /**< the parsed VALUE (owned until applied) */
} io_override;

/** Parses override text number (1-based) into o, reporting problems. Returns 0 if usable. */
int io_override_parse(const char *text, int number, io_override *o, io_diags *d);
/** Applies o to the document's root mapping (moves o->value into the tree). Returns 0 on success. */
int io_override_apply(io_override *o, ynode *root, io_diags *d);
/** Frees what o still owns. */
void io_override_free(io_override *o);

#endif
