# expect: FILE: file is empty; expected a YAML mapping with name, joints and fk (FK-expression form) or convention (DH form)
