/*  Loaded by the test files that name cpop's modules as cpop(Module):
    the alias cpop points at pl/ beside this directory.
*/

:- multifile user:file_search_path/2.
:- dynamic user:file_search_path/2.

:- prolog_load_context(directory, Dir),
   atom_concat(Dir, '/../pl', PlDir),
   (   user:file_search_path(cpop, PlDir)
   ->  true
   ;   asserta(user:file_search_path(cpop, PlDir))
   ).
