# bash completion for alley, made by './alley completion' (tools/alley-completion.bash, with the
# commands of `./alley help` filled in): source <(./alley completion), or ./alley setup --completion.
# A command's options come from its --help (which runs nothing), asked of the alley typed (else of
# the one that made this script) when first completed, then kept for the shell.
_alley_commands="@COMMANDS@"
_alley() {
  local cur=${COMP_WORDS[COMP_CWORD]} alley=${COMP_WORDS[0]/#\~/$HOME}
  [[ -x $alley ]] || alley=$(type -P "$alley") || alley="@ALLEY@"
  if ((COMP_CWORD == 1)); then
    mapfile -t COMPREPLY < <(compgen -W "$_alley_commands --help --version" -- "$cur")
    return
  fi
  [[ $cur == -* ]] || return 0   # a value or a file: bash's own completion (-o default)
  local cmd=${COMP_WORDS[1]} var
  var=_alley_options_${cmd//[^a-zA-Z0-9]/_}
  if [[ -z ${!var+set} ]]; then
    printf -v "$var" '%s ' $({ "$alley" "$cmd" --help 2>/dev/null </dev/null; echo --help --version; } |
                               grep -oE -- '--[a-zA-Z0-9][a-zA-Z0-9-]*' | sort -u)
  fi
  mapfile -t COMPREPLY < <(compgen -W "${!var}" -- "$cur")
}
complete -o bashdefault -o default -F _alley alley ./alley
