/* yaml_tree.h — private: a small YAML node tree with source positions, built from libyaml events.
 *
 * This is the only interface between the scenario loader and libyaml (yaml_tree.c is the only
 * file that includes <yaml.h>). The tree keeps mappings in source order, duplicate keys
 * included, so that the binder can report them. Aliases, anchors and tags are rejected here,
 * as are a second document and nesting deeper than YTREE_MAX_DEPTH.
 */
#ifndef CDPR_IO_YAML_TREE_H
#define CDPR_IO_YAML_TREE_H

#include <stddef.h>

#include "io/io_diag.h"

/** Deepest nesting of mappings and lists accepted. */
#define YTREE_MAX_DEPTH 64

/** Kinds of node. */
typedef enum ynode_kind { YNODE_SCALAR = 0, YNODE_MAP = 1, YNODE_SEQ = 2 } ynode_kind;

/** One node. Mappings keep parallel arrays of keys (scalars) and values; lists use vals only. */
typedef struct ynode {
    ynode_kind kind;
    int origin;          /**< IO_ORIGIN_FILE or the override number */
    int line, col;       /**< 1-based position of the node's first character */
    int plain;           /**< scalar written without quotes (only plain scalars can be numbers) */
    int poisoned;        /**< already reported (alias, tag, complex key): binders skip it silently */
    char *text;          /**< scalar text, NUL-terminated (NULL for collections) */
    size_t len;          /**< scalar length in bytes */
    int n, cap;          /**< number of entries / capacity */
    struct ynode **keys; /**< mapping keys (NULL for lists) */
    struct ynode **vals; /**< mapping values or list items */
} ynode;

/** Where a parsed text sits in the user's input: the file, or one --set override. */
typedef struct ytree_place {
    int origin;     /**< IO_ORIGIN_FILE or the override number k */
    int fixed_line; /**< 0: lines as in the text; k: every node reports line k (an override) */
    int col_offset; /**< added to every column (the length of "KEY=" for an override value) */
} ytree_place;

/** Parses one YAML document. Returns 0 when a tree (or an empty document: *root == NULL) was
 *  built — problems such as aliases may still have been reported — or -1 after a fatal problem
 *  (syntax error, second document, too deep, out of memory), with *root == NULL. */
int ytree_parse(const char *text, size_t length, const ytree_place *place, io_diags *d, ynode **root);

/** A new empty mapping or list, or a scalar copy of text (NULL on allocation failure). */
ynode *ynode_new(ynode_kind kind, int origin, int line, int col);
/** A new scalar holding a copy of text[0..len). */
ynode *ynode_new_scalar(const char *text, size_t len, int plain, int origin, int line, int col);
/** Appends an entry (key NULL for a list). Returns -1 on allocation failure. */
int ynode_append(ynode *parent, ynode *key, ynode *val);
/** Frees a node and everything under it (NULL is fine). */
void ynode_free(ynode *n);
/** Index of the first entry of map whose key is key, or -1. */
int ymap_index(const ynode *map, const char *key);
/** The value of the first entry with that key, or NULL. */
ynode *ymap_get(const ynode *map, const char *key);
/** 1 if the node is a plain empty, "~" or "null" scalar (YAML's null). */
int ynode_is_null(const ynode *n);
/** "a mapping", "a list", "an empty value" or "a scalar": for messages. */
const char *ynode_kind_phrase(const ynode *n);

#endif
