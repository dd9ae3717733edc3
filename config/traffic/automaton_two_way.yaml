# Two lanes in each direction, Nagel-Schreckenberg with lane changing (Zhou & Chen 2014 mix);
# keys and defaults: src/bridgevbi/config/schemas/automaton.schema.json
method: cellular_automaton
seed: 1
