"""Report strings in English and Portuguese (the paper's clinic is in Lisbon), chosen per report.

`text(lang, key, **fields)` formats one string; `measure_label(lang, key)` names a measure
("child.left_shoulder_abduction_rom" -> "Shoulder abduction, left - range"). Portuguese is
European Portuguese.
"""

from __future__ import annotations

LANGUAGES = ("en", "pt")

_TEXT: dict[str, dict[str, str]] = {
    "title": {"en": "Motor-skill progress report", "pt": "Relatório de evolução motora"},
    "child": {"en": "Child", "pt": "Criança"},
    "age": {"en": "Age during the sessions", "pt": "Idade durante as sessões"},
    "age_unknown": {"en": "birth month not on record", "pt": "mês de nascimento não registado"},
    "age_range": {"en": "{low} to {high} years", "pt": "{low} a {high} anos"},
    "therapists": {"en": "Therapists", "pt": "Terapeutas"},
    "period": {"en": "Sessions", "pt": "Sessões"},
    "period_value": {"en": "{n} processed recordings, {first} to {last}",
                     "pt": "{n} gravações processadas, de {first} a {last}"},
    "generated": {"en": "Generated", "pt": "Gerado em"},
    "page": {"en": "Page {page} of {total}", "pt": "Página {page} de {total}"},
    "confidential": {
        "en": "Pseudonymised clinical record - for the clinical team only.",
        "pt": "Registo clínico pseudonimizado - apenas para a equipa clínica.",
    },
    "summary": {"en": "Summary of measures and trends", "pt": "Resumo das medidas e tendências"},
    "summary_intro": {
        "en": "Values of the first and the last session, and the least-squares trend per month "
              "over the sessions of good data quality, with its 95 % confidence interval. "
              "A trend marked * has an interval that excludes zero.",
        "pt": "Valores da primeira e da última sessão e a tendência por mês (mínimos quadrados) "
              "nas sessões com dados de boa qualidade, com o intervalo de confiança de 95 %. "
              "Uma tendência marcada com * tem um intervalo que exclui o zero.",
    },
    "measure": {"en": "Measure", "pt": "Medida"},
    "unit": {"en": "Unit", "pt": "Unidade"},
    "first": {"en": "First", "pt": "Primeira"},
    "last": {"en": "Last", "pt": "Última"},
    "trend": {"en": "Trend / month (95 % CI)", "pt": "Tendência / mês (IC 95 %)"},
    "n_sessions": {"en": "n", "pt": "n"},
    "no_trend": {"en": "too few sessions", "pt": "sessões insuficientes"},
    "charts": {"en": "Measures across sessions", "pt": "Medidas ao longo das sessões"},
    "charts_intro": {
        "en": "Filled points: sessions of good data quality (they define the trend line and its "
              "shaded 95 % band). Hollow red points: sessions with low coverage or low confidence, "
              "shown but not used for the trend. Implausible bone lengths are noted per session "
              "and in the data-quality table; they scale distances and speeds, not angles.",
        "pt": "Pontos cheios: sessões com dados de boa qualidade (definem a reta de tendência e a "
              "faixa de 95 %). Pontos vazios a vermelho: sessões com cobertura ou confiança "
              "baixas, mostradas mas não usadas na tendência. Ossos implausíveis são indicados "
              "por sessão e na tabela de qualidade; afetam distâncias e velocidades, não ângulos.",
    },
    "chart_date": {"en": "session date", "pt": "data da sessão"},
    "chart_good": {"en": "good quality", "pt": "boa qualidade"},
    "chart_poor": {"en": "poor data", "pt": "dados fracos"},
    "chart_empty": {"en": "no session with this measure yet",
                    "pt": "ainda sem sessões com esta medida"},
    "chart_trend": {"en": "trend", "pt": "tendência"},
    "sessions": {"en": "Sessions", "pt": "Sessões"},
    "session_heading": {"en": "Session {day} (recording {recording})",
                        "pt": "Sessão {day} (gravação {recording})"},
    "session_meta": {
        "en": "Therapist: {therapist}. Activity: {activity}. Duration {duration}. Child's height on "
              "record: {height}. Imitation scored over {segments} segment(s) with both people.",
        "pt": "Terapeuta: {therapist}. Atividade: {activity}. Duração {duration}. Altura registada "
              "da criança: {height}. Imitação avaliada em {segments} segmento(s) com as duas "
              "pessoas.",
    },
    "confidence": {"en": "Conf.", "pt": "Conf."},
    "value": {"en": "Value", "pt": "Valor"},
    "none": {"en": "none", "pt": "nenhum"},
    "not_recorded": {"en": "not recorded", "pt": "não registado"},
    "snapshots": {"en": "Skeleton snapshots", "pt": "Instantâneos do esqueleto"},
    "snapshots_intro": {
        "en": "Reconstructed 3D skeletons (metres, seen from the camera) at representative frames "
              "of the latest session: the child in blue, the therapist in orange.",
        "pt": "Esqueletos 3D reconstruídos (metros, vistos da câmara) em imagens representativas "
              "da sessão mais recente: a criança a azul, o terapeuta a laranja.",
    },
    "snapshot_caption": {"en": "frame {frame} ({time})", "pt": "imagem {frame} ({time})"},
    "methods": {"en": "Methods and data quality", "pt": "Métodos e qualidade dos dados"},
    "camera_line": {"en": "Camera, recording {ids}: {what}", "pt": "Câmara, gravação {ids}: {what}"},
    "camera_camera": {"en": "calibrated with people at known distances.",
                      "pt": "calibrada com pessoas a distâncias conhecidas."},
    "camera_intrinsics": {"en": "calibrated (measured intrinsics).",
                          "pt": "calibrada (parâmetros intrínsecos medidos)."},
    "camera_people": {"en": "not calibrated: distances estimated from the people's recorded "
                            "heights, about ±{pct} % of each distance (±{m} m at 3 m).",
                      "pt": "não calibrada: distâncias estimadas a partir das alturas registadas "
                            "das pessoas, cerca de ±{pct} % de cada distância (±{m} m a 3 m)."},
    "camera_default": {"en": "not calibrated: a typical camera of its kind was assumed; distances "
                             "about ±{pct} % of each distance (±{m} m at 3 m).",
                       "pt": "não calibrada: foi assumida uma câmara típica do seu tipo; "
                             "distâncias cerca de ±{pct} % de cada distância (±{m} m a 3 m)."},
    "camera_general": {"en": "not calibrated: the clinic's general focal model; distances may be "
                             "off by an unknown amount.",
                       "pt": "não calibrada: o modelo focal geral da clínica; as distâncias podem "
                             "ter um erro desconhecido."},
    "camera_paper": {"en": "the paper's focal model (its Kinect set-up); distances are right only "
                           "for that set-up.",
                     "pt": "o modelo focal do artigo (a sua Kinect); as distâncias só estão certas "
                           "nessa montagem."},
    "methods_text": {
        "en": "Both people are reconstructed in 3D from the session video, frame by frame, by a "
              "pose backend, and placed in depth with CRMH-p: the depth of each person follows "
              "d = mu f / (s alpha) (eq. 2 of Santos et al.) with a focal length f regressed on "
              "the person's recorded height. Ranges of motion are the 5th to 95th percentile of "
              "each joint angle relative to the trunk; smoothness is the spectral arc length "
              "(SPARC, Balasubramanian et al. 2015) and the log dimensionless jerk (Hogan and "
              "Sternad 2009) of wrist movements; imitation is the dynamic-time-warping distance "
              "between the child's and the therapist's arm angles at the best lag. Quality flags: "
              "child reconstructed in under 50 % of frames, median landmark confidence under "
              "0.5, or bone lengths implausible for the recorded height.",
        "pt": "As duas pessoas são reconstruídas em 3D a partir do vídeo da sessão, imagem a "
              "imagem, por um modelo de pose, e colocadas em profundidade com o CRMH-p: a "
              "profundidade de cada pessoa segue d = mu f / (s alpha) (eq. 2 de Santos et al.), "
              "com uma distância focal f obtida por regressão sobre a altura registada da pessoa. "
              "As amplitudes de movimento são o intervalo entre os percentis 5 e 95 de cada "
              "ângulo articular em relação ao tronco; a fluidez é o comprimento de arco espectral "
              "(SPARC, Balasubramanian et al. 2015) e o jerk adimensional logarítmico (Hogan e "
              "Sternad 2009) dos movimentos dos pulsos; a imitação é a distância de alinhamento "
              "temporal dinâmico (DTW) entre os ângulos dos braços da criança e do terapeuta, no "
              "melhor atraso. Alertas de qualidade: criança reconstruída em menos de 50 % das "
              "imagens, confiança mediana abaixo de 0,5, ou ossos com comprimentos implausíveis "
              "para a altura registada.",
    },
    "backend": {"en": "Pose backend", "pt": "Modelo de pose"},
    "placement": {"en": "Placement", "pt": "Colocação"},
    "focal_model": {"en": "Focal model", "pt": "Modelo focal"},
    "coverage_child": {"en": "Child %", "pt": "Criança %"},
    "coverage_therapist": {"en": "Therapist %", "pt": "Terapeuta %"},
    "coverage_both": {"en": "Both %", "pt": "Ambos %"},
    "flags": {"en": "Quality flags", "pt": "Alertas de qualidade"},
    "date": {"en": "Date", "pt": "Data"},
    "unprocessed": {"en": "Sessions in the period without a processed recording (not in this "
                          "report): {days}.",
                    "pt": "Sessões do período sem gravação processada (não incluídas neste "
                          "relatório): {days}."},
    "notes": {"en": "Notes", "pt": "Notas"},
    "no_notes": {"en": "(no notes)", "pt": "(sem notas)"},
    "flag.low-coverage": {"en": "low coverage", "pt": "cobertura baixa"},
    "flag.roles-unconfirmed": {"en": "roles not confirmed, low confidence (confirm who is who "
                                     "in review)",
                               "pt": "papéis não confirmados, confiança baixa (confirme quem é "
                                     "quem na revisão)"},
    "flag.low-confidence": {"en": "low confidence", "pt": "confiança baixa"},
    "flag.implausible-bones": {"en": "implausible bone lengths", "pt": "ossos implausíveis"},
    "flag.no-child": {"en": "child not identified (no track has the child's role; set the roles "
                            "when reviewing the run)",
                      "pt": "criança não identificada (nenhuma pista tem o papel de criança; "
                            "defina os papéis na revisão)"},
    "left": {"en": "left", "pt": "esquerdo"},
    "right": {"en": "right", "pt": "direito"},
    "range": {"en": "range", "pt": "amplitude"},
    "peak": {"en": "peak", "pt": "máximo"},
}

_MEASURE_NAMES: dict[str, dict[str, str]] = {
    "shoulder_flexion": {"en": "Shoulder flexion", "pt": "Flexão do ombro"},
    "shoulder_abduction": {"en": "Shoulder abduction", "pt": "Abdução do ombro"},
    "elbow_flexion": {"en": "Elbow flexion", "pt": "Flexão do cotovelo"},
    "hip_flexion": {"en": "Hip flexion", "pt": "Flexão da anca"},
    "knee_flexion": {"en": "Knee flexion", "pt": "Flexão do joelho"},
    "wrist_sparc": {"en": "Wrist smoothness SPARC", "pt": "Fluidez do pulso SPARC"},
    "wrist_ldlj": {"en": "Wrist smoothness LDLJ", "pt": "Fluidez do pulso LDLJ"},
    "quantity_of_motion": {"en": "Quantity of motion", "pt": "Quantidade de movimento"},
    "time_active": {"en": "Time active", "pt": "Tempo ativo"},
    "proximity_median": {"en": "Distance to therapist (median)",
                         "pt": "Distância ao terapeuta (mediana)"},
    "proximity_close": {"en": "Time within 1.2 m of therapist",
                        "pt": "Tempo a menos de 1,2 m do terapeuta"},
    "imitation_distance": {"en": "Imitation distance (DTW)", "pt": "Distância de imitação (DTW)"},
    "imitation_lag": {"en": "Imitation lag", "pt": "Atraso da imitação"},
    "coverage_child": {"en": "Coverage: child", "pt": "Cobertura: criança"},
    "coverage_therapist": {"en": "Coverage: therapist", "pt": "Cobertura: terapeuta"},
    "coverage_both": {"en": "Coverage: both", "pt": "Cobertura: ambos"},
}

_UNITS = {"deg": "°", "m": "m", "m/s": "m/s", "s": "s", "%": "%", "": "-"}


def check_lang(lang: str) -> str:
    from clinic_app.domain.errors import InvalidInput

    if lang not in LANGUAGES:
        raise InvalidInput(f"The report language must be one of {', '.join(LANGUAGES)}, "
                           f"not {lang!r}.")
    return lang


def text(lang: str, key: str, **fields: object) -> str:
    entry = _TEXT[key]
    s = entry.get(lang) or entry["en"]
    return s.format(**fields) if fields else s


def unit_symbol(unit: str) -> str:
    return _UNITS.get(unit, unit)


def measure_label(lang: str, key: str) -> str:
    """A readable name of a measure key of metrics.catalogue, in `lang`."""
    name = key.split(".", 1)[1] if "." in key else key
    if name in _MEASURE_NAMES:
        return _MEASURE_NAMES[name][lang]
    side, rest = name.split("_", 1)
    if side in ("left", "right"):
        for suffix in ("_rom", "_peak"):
            if rest.endswith(suffix):
                base = _MEASURE_NAMES[rest[: -len(suffix)]][lang]
                kind = text(lang, "range" if suffix == "_rom" else "peak")
                return f"{base}, {text(lang, side)} - {kind}"
        return f"{_MEASURE_NAMES[rest][lang]}, {text(lang, side)}"
    raise KeyError(key)


def flag_label(lang: str, flag: str) -> str:
    key = f"flag.{flag}"
    return text(lang, key) if key in _TEXT else flag


def series_label(lang: str, key: str) -> str:
    """The legend entry of one key in a grouped chart: its side, or what it covers."""
    name = key.split(".", 1)[1] if "." in key else key
    if name.startswith(("left_", "right_")):
        return text(lang, name.split("_", 1)[0])
    if name.startswith("coverage_"):
        return {"child": text(lang, "child"), "therapist": text(lang, "therapists")[:-1]
                if lang == "en" else "Terapeuta", "both": "both" if lang == "en"
                else "ambos"}[name.split("_", 1)[1]]
    return measure_label(lang, key)


def group_label(lang: str, keys: list[str]) -> str:
    """The title of a chart of several keys (left/right sides, or the coverages)."""
    if len(keys) == 1:
        return measure_label(lang, keys[0])
    name = keys[0].split(".", 1)[1] if "." in keys[0] else keys[0]
    if name.startswith("coverage_"):
        return "Coverage" if lang == "en" else "Cobertura"
    label = measure_label(lang, keys[0])
    return label.replace(f", {text(lang, 'left')}", "")
