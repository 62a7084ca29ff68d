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
    "period_one": {"en": "1 processed recording, on {first}",
                   "pt": "1 gravação processada, em {first}"},
    "age_one": {"en": "{age} years", "pt": "{age} anos"},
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
        "en": "Measures with a trend only. Filled points: sessions of good data quality (they "
              "define the trend line; the shaded 95 % band from 5 sessions). Hollow red points: "
              "sessions with low coverage or low confidence, shown but not used for the trend. "
              "Axes stay within the values a measure can take.",
        "pt": "Apenas medidas com tendência. Pontos cheios: sessões com dados de boa qualidade "
              "(definem a reta de tendência; a faixa de 95 % a partir de 5 sessões). Pontos "
              "vazios a vermelho: sessões com cobertura ou confiança baixas, mostradas mas não "
              "usadas na tendência. Os eixos ficam dentro dos valores que a medida pode ter.",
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
    "confidence": {"en": "Median confidence", "pt": "Confiança mediana"},
    "value": {"en": "Value", "pt": "Valor"},
    "none": {"en": "none", "pt": "nenhum"},
    "not_recorded": {"en": "not recorded", "pt": "não registado"},
    "snapshots": {"en": "Skeleton snapshots", "pt": "Instantâneos do esqueleto"},
    "snapshots_intro": {
        "en": "Reconstructed 3D skeletons of the latest session, seen from beside the camera, "
              "on the floor (grey): the child in orange, the therapist in blue, as in the "
              "application. Frames: the child's highest arm and moments spread over the "
              "session.",
        "pt": "Esqueletos 3D reconstruídos da sessão mais recente, vistos de junto da câmara, "
              "sobre o chão (cinzento): a criança a laranja, o terapeuta a azul, como na "
              "aplicação. Imagens: o braço mais alto da criança e momentos distribuídos pela "
              "sessão.",
    },
    "snapshot_caption": {"en": "frame {frame} ({time})", "pt": "imagem {frame} ({time})"},
    "mesh_snapshots_intro": {
        "en": "The same moments as body meshes (the CRMH backend's SMPL bodies, placed as the "
              "skeletons), seen from the camera: the child in orange, the therapist in blue.",
        "pt": "Os mesmos momentos como malhas do corpo (os corpos SMPL do CRMH, colocados como "
              "os esqueletos), vistos da câmara: a criança a laranja, o terapeuta a azul.",
    },
    "methods": {"en": "Methods and data quality", "pt": "Métodos e qualidade dos dados"},
    "camera_line": {"en": "Camera, recording {ids}: {what}", "pt": "Câmara, gravação {ids}: {what}"},
    "camera_camera": {"en": "calibrated with people at known distances.",
                      "pt": "calibrada com pessoas a distâncias conhecidas."},
    "camera_intrinsics": {"en": "calibrated: its measured intrinsics give the focal length, so "
                                "distances are as good as that calibration.",
                          "pt": "calibrada: os seus parâmetros intrínsecos medidos dão a "
                                "distância focal, pelo que as distâncias valem o que vale essa "
                                "calibração."},
    "camera_people": {"en": "not calibrated: distances estimated from the people's recorded "
                            "heights, about ±{pct} % of each distance (±{m} m at 3 m).",
                      "pt": "não calibrada: distâncias estimadas a partir das alturas registadas "
                            "das pessoas, cerca de ±{pct} % de cada distância (±{m} m a 3 m)."},
    "camera_default": {"en": "not calibrated: a typical camera of its kind was assumed; distances "
                             "about ±{pct} % of each distance (±{m} m at 3 m).",
                       "pt": "não calibrada: foi assumida uma câmara típica do seu tipo; "
                             "distâncias cerca de ±{pct} % de cada distância (±{m} m a 3 m)."},
    "camera_general": {"en": "not calibrated: the clinic's general focal model was used; "
                             "distances may be off by an unknown amount. Calibrate the camera "
                             "for distances in metres you can rely on.",
                       "pt": "não calibrada: foi usado o modelo focal geral da clínica; as "
                             "distâncias podem ter um erro desconhecido. Calibre a câmara para "
                             "ter distâncias em metros fiáveis."},
    "camera_paper": {"en": "not calibrated: the focal model of the paper (Santos et al., fitted "
                           "on their Kinect set-up) was used; distances are right only for that "
                           "set-up. Calibrate the camera for distances in metres you can rely "
                           "on; angles do not depend on it.",
                     "pt": "não calibrada: foi usado o modelo focal do artigo (Santos et al., "
                           "ajustado à sua montagem com Kinect); as distâncias só estão certas "
                           "nessa montagem. Calibre a câmara para ter distâncias em metros "
                           "fiáveis; os ângulos não dependem dela."},
    "methods_text": {
        "en": "Both people are reconstructed in 3D from the session video, frame by frame, by a "
              "pose backend, and placed in depth with CRMH-p: the depth of each person follows "
              "d = mu f / (s alpha) (eq. 2 of Santos et al.) with a focal length f regressed on "
              "the person's recorded height. Ranges of motion are the 5th to 95th percentile of "
              "each joint angle, defined after the ISB where the skeleton allows (Wu et al. "
              "2002, 2005: the shoulder's elevation, plane of elevation and axial rotation "
              "against the thorax, hip flexion against the pelvis); smoothness is the spectral "
              "arc length "
              "(SPARC, Balasubramanian et al. 2015) and the log dimensionless jerk (Hogan and "
              "Sternad 2009) of wrist movements; imitation is the dynamic-time-warping distance "
              "between the child's and the therapist's arm angles at the best lag. Quality flags: "
              "child reconstructed in under 50 % of frames, median landmark confidence under "
              "0.5, or bone lengths implausible for the recorded height (outside 0.7 to 1.4 times "
              "the length expected from it).",
        "pt": "As duas pessoas são reconstruídas em 3D a partir do vídeo da sessão, imagem a "
              "imagem, por um modelo de pose, e colocadas em profundidade com o CRMH-p: a "
              "profundidade de cada pessoa segue d = mu f / (s alpha) (eq. 2 de Santos et al.), "
              "com uma distância focal f obtida por regressão sobre a altura registada da pessoa. "
              "As amplitudes de movimento são o intervalo entre os percentis 5 e 95 de cada "
              "ângulo articular, definido segundo a ISB quando o esqueleto o permite (Wu et al. "
              "2002, 2005: elevação, plano de elevação e rotação axial do ombro em relação ao "
              "tórax, flexão da anca em relação à bacia); a fluidez é o comprimento de arco "
              "espectral "
              "(SPARC, Balasubramanian et al. 2015) e o jerk adimensional logarítmico (Hogan e "
              "Sternad 2009) dos movimentos dos pulsos; a imitação é a distância de alinhamento "
              "temporal dinâmico (DTW) entre os ângulos dos braços da criança e do terapeuta, no "
              "melhor atraso. Alertas de qualidade: criança reconstruída em menos de 50 % das "
              "imagens, confiança mediana abaixo de 0,5, ou ossos com comprimentos implausíveis "
              "para a altura registada (fora de 0,7 a 1,4 vezes o comprimento esperado).",
    },
    "backend": {"en": "Pose backend", "pt": "Modelo de pose"},
    "placement": {"en": "Placement", "pt": "Colocação"},
    "focal_model": {"en": "Focal model", "pt": "Modelo focal"},
    "coverage_child": {"en": "Child in view (%)", "pt": "Criança visível (%)"},
    "coverage_therapist": {"en": "Therapist in view (%)", "pt": "Terapeuta visível (%)"},
    "coverage_both": {"en": "Both in view (%)", "pt": "Ambos visíveis (%)"},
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

#: Measure names as templates: {side} takes ", left" in English and the side agreeing with the
#: joint's gender in Portuguese ("ombro esquerdo", "anca esquerda").
_MEASURE_NAMES: dict[str, dict[str, str]] = {
    "shoulder_elevation": {"en": "Shoulder elevation{side}", "pt": "Elevação do ombro{side}"},
    "shoulder_elevation_plane": {"en": "Plane of shoulder elevation{side}",
                                 "pt": "Plano de elevação do ombro{side}"},
    "shoulder_axial_rotation": {"en": "Shoulder axial rotation{side}",
                                "pt": "Rotação axial do ombro{side}"},
    # keys of earlier versions (metrics.catalogue.LEGACY_ANGLES): planar angles, not the ISB's
    "shoulder_flexion": {"en": "Shoulder flexion{side} (planar, earlier version)",
                         "pt": "Flexão do ombro{side} (planar, versão anterior)"},
    "shoulder_abduction": {"en": "Shoulder abduction{side} (planar, earlier version)",
                           "pt": "Abdução do ombro{side} (planar, versão anterior)"},
    "elbow_flexion": {"en": "Elbow flexion{side}", "pt": "Flexão do cotovelo{side}"},
    "hip_flexion": {"en": "Hip flexion{side}", "pt": "Flexão da anca{side}", "gender": "f"},
    "knee_flexion": {"en": "Knee flexion{side}", "pt": "Flexão do joelho{side}"},
    "wrist_sparc": {"en": "Wrist smoothness{side} (SPARC)", "pt": "Fluidez do pulso{side} (SPARC)"},
    "wrist_ldlj": {"en": "Wrist smoothness{side} (LDLJ)", "pt": "Fluidez do pulso{side} (LDLJ)"},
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
    "coverage": {"en": "Coverage", "pt": "Cobertura"},
}

from clinic_app.reports.i18n_layout import LAYOUT_TEXT  # noqa: E402 - after the table it extends

_TEXT.update(LAYOUT_TEXT)

_SIDES = {"en": {"left": ", left", "right": ", right"},
          "pt": {"left": " esquerdo", "right": " direito"},
          "pt-f": {"left": " esquerda", "right": " direita"}}

#: Dimensionless measures print no unit (never "-1.83 -").
_UNITS = {"deg": "°", "m": "m", "m/s": "m/s", "s": "s", "%": "%", "": ""}

_MONTHS = {"en": ("Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov",
                  "Dec"),
           "pt": ("jan", "fev", "mar", "abr", "mai", "jun", "jul", "ago", "set", "out", "nov",
                  "dez")}


def month_label(lang: str, day) -> str:
    """A chart tick: "Mar 2026" / "mar 2026"."""
    return f"{_MONTHS[lang][day.month - 1]} {day.year}"


def day_label(lang: str, day) -> str:
    """A chart tick within a month or two: "2 Mar" / "2 mar"."""
    return f"{day.day} {_MONTHS[lang][day.month - 1]}"


def check_lang(lang: str) -> str:
    from clinic_app.domain.errors import InvalidInput

    if lang not in LANGUAGES:
        raise InvalidInput("The report language must be one of {languages}, not {lang!r}.",
                           languages=', '.join(LANGUAGES), lang=lang)
    return lang


def text(lang: str, key: str, **fields: object) -> str:
    entry = _TEXT[key]
    s = entry.get(lang) or entry["en"]
    return s.format(**fields) if fields else s


def unit_symbol(unit: str) -> str:
    return _UNITS.get(unit, unit)


def measure_label(lang: str, key: str) -> str:
    """A readable name of a measure key of metrics.catalogue, in `lang`.

    "child.left_shoulder_abduction_rom" -> "Shoulder abduction, left – range";
    "child.left_hip_flexion_rom" in Portuguese -> "Flexão da anca esquerda – amplitude".
    """
    name = key.split(".", 1)[1] if "." in key else key
    if name in _MEASURE_NAMES:
        return _MEASURE_NAMES[name][lang].format(side="")
    side, rest = name.split("_", 1)
    if side not in ("left", "right"):
        raise KeyError(key)
    kind = ""
    for suffix in ("_rom", "_peak"):
        if rest.endswith(suffix):
            rest = rest[: -len(suffix)]
            kind = " – " + text(lang, "range" if suffix == "_rom" else "peak")
    entry = _MEASURE_NAMES[rest]
    sides = _SIDES["pt-f" if lang == "pt" and entry.get("gender") == "f" else lang]
    return entry[lang].format(side=sides[side]) + kind


def family_label(lang: str, family: str) -> str:
    """The name of a measure family of reports.guide, without side: "Hip flexion"."""
    return _MEASURE_NAMES[family][lang].format(side="")


def flag_label(lang: str, flag: str) -> str:
    key = f"flag.{flag}"
    return text(lang, key) if key in _TEXT else flag


def series_label(lang: str, key: str) -> str:
    """The legend entry of one key in a grouped chart: its side, or whom it covers."""
    name = key.split(".", 1)[1] if "." in key else key
    if name.startswith(("left_", "right_")):
        return text(lang, name.split("_", 1)[0])
    if name.startswith("coverage_"):
        return text(lang, "whom_" + name.split("_", 1)[1])
    return measure_label(lang, key)


def group_label(lang: str, keys: list[str]) -> str:
    """The title of a chart of several keys (left/right sides, or the coverages)."""
    if len(keys) == 1:
        return measure_label(lang, keys[0])
    name = keys[0].split(".", 1)[1] if "." in keys[0] else keys[0]
    if name.startswith("coverage_"):
        return _MEASURE_NAMES["coverage"][lang]
    side, rest = name.split("_", 1)
    kind = ""
    for suffix in ("_rom", "_peak"):
        if rest.endswith(suffix):
            rest = rest[: -len(suffix)]
            kind = " – " + text(lang, "range" if suffix == "_rom" else "peak")
    return _MEASURE_NAMES[rest][lang].format(side="") + kind
