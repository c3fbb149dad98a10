/* schema.h — private: the table-driven schema of scenario files, the binder and the writer.
 *
 * A section of a scenario file (robot, trajectory, ...) is described by a schema_section: its
 * key, the table of its fields, where in cdpr_scenario it lands, and hooks for defaults,
 * validation and normalisation. Each field has a key, a type, an offset into the struct being
 * filled, a unit and one sentence of documentation. The same tables drive binding (strict
 * checks, source marks), writing (resolved.yaml) and the schema reference (docs/scenario.md).
 *
 * Adding a section: write src/io/schema_<name>.c defining `const schema_section
 * schema_section_<name>`, add X(<name>) to CDPR_SCHEMA_SECTIONS below, and give cdpr_scenario a
 * member for it. The engine (schema_bind.c, schema_write.c, scenario.c) does not change.
 */
#ifndef CDPR_IO_SCHEMA_H
#define CDPR_IO_SCHEMA_H

#include <stddef.h>
#include <stdio.h>

#include "cdpr/scenario.h"
#include "io/io_diag.h"
#include "io/yaml_tree.h"

/** The sections of a scenario file, in the order they are bound and written. */
#define CDPR_SCHEMA_SECTIONS(X) X(robot) X(trajectory) X(simulation) X(output) X(damper) X(sensors) X(control) X(wind) X(filter) X(model_error)

/** Field types. */
typedef enum schema_type {
    ST_DOUBLE = 0, /**< double, finite */
    ST_INT,        /**< int, decimal digits only */
    ST_BOOL,       /**< int 0/1 from true/false */
    ST_VEC,        /**< n doubles from a list of exactly n numbers (cdpr_vec3 is 3 doubles) */
    ST_ENUM,       /**< int from a name of aux (schema_enum) */
    ST_MAP,        /**< nested mapping of aux (schema_table), fields relative to base + offset */
    ST_CUSTOM,     /**< anything else: aux is a schema_custom */
    ST_SEED        /**< uint64_t from decimal digits (random seeds) */
} schema_type;

/** Field flags. */
enum {
    SF_REQUIRED = 1, /**< a missing key is an error */
    SF_NOWRITE = 2   /**< an input alternative (shape, diameter, ...): never written back */
};

/** One name of an enumeration and its value. */
typedef struct schema_enum_value {
    const char *name;
    int value;
} schema_enum_value;

/** An enumeration. */
typedef struct schema_enum {
    const schema_enum_value *values;
    int n;
} schema_enum;

typedef struct io_binder io_binder;
typedef struct io_writer io_writer;
typedef struct schema_field schema_field;
typedef struct schema_table schema_table;

/** Hooks of a custom field. */
typedef struct schema_custom {
    const char *type_doc; /**< type shown in the reference, e.g. "list of mappings" */
    /** Binds node (already known to be present) into base; reports problems through the binder. */
    void (*bind)(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f);
    /** Writes the field's key and value (NULL: not written). */
    void (*write)(io_writer *w, const schema_field *f, const void *base);
    const schema_table *item_table; /**< nested mapping or list entries: their table (for the reference) */
    int list;                       /**< 1: a list of item_table mappings, 0: a single mapping */
    size_t item_size;               /**< lists of mappings: size of one entry's struct */
    void (*item_default)(void *item); /**< lists of mappings: fills an entry with its defaults */
    const char *default_doc;        /**< default shown in the reference when none can be printed */
    /* for cdpr_scenario_keys (schema_keys.c): */
    int key_type;                   /**< a scalar-like value: its cdpr_key_type (0 = walk item_table/alt_tables) */
    int key_n;                      /**< numbers in it (CDPR_KEY_VECTOR, CDPR_KEY_MATRIX) */
    /** Lists: the number of entries present in base (the struct holding the field). */
    int (*n_items)(const void *base);
    /** Lists: entry i (0-based) of base, or NULL. */
    const void *(*item_at)(const void *base, int i);
    const schema_table *const *alt_tables; /**< mappings of several forms (a shape): each form's table, NULL-terminated */
} schema_custom;

/** One key of a mapping. */
struct schema_field {
    const char *key;      /**< key in the file */
    schema_type type;     /**< how the value is read */
    size_t offset;        /**< byte offset of the target in the struct being filled */
    int n;                /**< ST_VEC: number of components */
    unsigned flags;       /**< SF_* */
    const char *unit;     /**< SI unit, "" if none */
    const char *doc;      /**< one sentence */
    const void *aux;      /**< schema_enum (ST_ENUM), schema_table (ST_MAP), schema_custom (ST_CUSTOM) */
    int (*write_if)(const void *base); /**< written only if this returns nonzero (NULL: always) */
    const char *type_doc;    /**< reference: type shown instead of the generic one (NULL: generic) */
    const char *default_doc; /**< reference: default shown instead of the printed value (NULL: the value) */
};

/** The keys of one mapping. */
struct schema_table {
    const schema_field *fields;
    int n_fields;
    /** Called after the fields were bound: cross-field checks ("one of", "not both"). */
    void (*after)(io_binder *b, const ynode *map, const char *path, void *base);
    /** A nested table is written only if this returns nonzero (NULL: always). */
    int (*write_if)(const void *base);
};

/** One top-level section. */
typedef struct schema_section {
    const char *name;        /**< key in the file, and the first segment of field paths */
    const char *struct_path; /**< the path the validate functions use for it ("robot.damper"), or NULL = name */
    /** Pairs {validation name, key in the file} of fields the validate function names differently
     *  ({"rpy", "orientation"}), NULL-terminated; NULL: none. */
    const char *const *path_aliases;
    const char *doc;         /**< one sentence */
    const schema_table *table;
    size_t offset;           /**< of the section's struct in cdpr_scenario */
    int required;            /**< a scenario file must have it */
    long enabled_offset;     /**< >= 0: an `enabled` int there is set to 1 when the section is present */
    size_t state_size;       /**< scratch memory given to the hooks while the section binds (b->state) */
    /** Sets the defaults (all sections' defaults are set before any binding). */
    void (*defaults)(cdpr_scenario *sc);
    /** Validates the bound values, reporting through fn (NULL: nothing to check). */
    int (*validate)(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user);
    /** Normalises a valid scenario (e.g. a tower's tube becomes its I), NULL: nothing. */
    void (*finish)(cdpr_scenario *sc);
} schema_section;

#define SCHEMA_DECLARE(name) extern const schema_section schema_section_##name;
CDPR_SCHEMA_SECTIONS(SCHEMA_DECLARE)
#undef SCHEMA_DECLARE

/** The sections in order, NULL-terminated. */
extern const schema_section *const schema_sections[];

/* ---- the binder (schema_bind.c) ---- */

/** State of one load while values are bound. */
struct io_binder {
    cdpr_scenario *sc;
    io_diags *diags;
    struct cdpr_scenario_marks *marks;
    void *state;         /**< the current section's scratch (state_size bytes, zeroed) */
    char **err_paths;    /**< paths that had binding errors (validation issues under them are dropped) */
    int n_err, cap_err;
    int nomem;
};

/** Reports a problem at node (NULL: no position) under path. */
void io_error(io_binder *b, const ynode *at, const char *path, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
/** Records where path stood. */
void io_mark_at(io_binder *b, const char *path, const ynode *at);
/** Joins parent and key into out ("a" + "b" -> "a.b"). */
void io_path_key(char *out, const char *parent, const char *key);
/** Joins parent and a 1-based index into out ("a" + 3 -> "a[3]"). */
void io_path_index(char *out, const char *parent, int index);

/** Reads a finite double. Returns 0, or -1 after reporting. */
int io_get_double(io_binder *b, const ynode *n, const char *path, double *out);
/** Refuses a value beyond the range of its unit (lengths in m, times in s; see CDPR_SCENARIO_MAX_*): 0, or -1
 *  after reporting. */
int io_check_range(io_binder *b, const ynode *n, const char *path, const char *unit, double v);
/** Reads an int. */
int io_get_int(io_binder *b, const ynode *n, const char *path, int *out);
/** Reads true/false. */
int io_get_bool(io_binder *b, const ynode *n, const char *path, int *out);
/** Reads a list of exactly count numbers. */
int io_get_vec(io_binder *b, const ynode *n, const char *path, int count, double *out);
/** Reads a name of e. */
int io_get_enum(io_binder *b, const ynode *n, const char *path, const schema_enum *e, int *out);
/** Checks that n is a list (reports otherwise). */
int io_expect_seq(io_binder *b, const ynode *n, const char *path, const char *what);
/** Checks the keys of map (duplicates, unknown) against t, then binds every field of t into base. */
void io_bind_table(io_binder *b, const ynode *map, const char *path, const schema_table *t, void *base);
/** Binds one present field. */
void io_bind_field(io_binder *b, const ynode *node, const char *path, const schema_field *f, void *base);
/** Reports keys of map not in the allowed list (and duplicates). allowed is NULL-terminated. */
void io_check_keys(io_binder *b, const ynode *map, const char *path, const char *const *allowed);

/* ---- the writer (schema_write.c) ---- */

/** Output state while writing YAML. */
struct io_writer {
    FILE *f;
    int indent;              /**< spaces before a key */
    int dash;                /**< the next key opens a list entry ("- ") */
    const cdpr_scenario *sc; /**< the scenario being written */
};

/** Starts a line with "key:" (no value, no newline). */
void io_w_key(io_writer *w, const char *key);
/** Writes a double exactly (17 significant digits). */
void io_w_double(FILE *f, double v);
/** Writes [a, b, ...] of count doubles. */
void io_w_vec(FILE *f, const double *v, int count);
/** Writes every writable field of t from base. */
void io_write_table(io_writer *w, const schema_table *t, const void *base);
/** Writes one field. */
void io_write_field(io_writer *w, const schema_field *f, const void *base);
/** The name of an enum value ("?" if none). */
const char *io_enum_name(const schema_enum *e, int value);

/** Writes the schema reference (Markdown tables) of every section. */
void io_write_reference(FILE *f);

#endif
